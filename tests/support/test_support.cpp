#include "test_support.h"

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/subdivision.h"

namespace polyhex::test {
namespace fs = std::filesystem;

std::string shared_dir() { return POLYHEX_SHARED_DIR; }
bool running_in_ci() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}
bool has_shared_meshes() { return fs::is_directory(shared_dir() + "/meshes"); }
std::string shared_mesh(const std::string& name) { return shared_dir() + "/meshes/" + name; }

std::string scratch_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "." + info->name();
  for (char& c : name)
    if (c == '/') c = '_';
  const fs::path dir = fs::path(POLYHEX_TEST_TMP) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TriMesh box_surface(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  TriMesh m;
  m.V.resize(8, 3);
  for (int i = 0; i < 8; ++i)
    m.V.row(i) << ((i & 1) ? hi.x() : lo.x()), ((i & 2) ? hi.y() : lo.y()), ((i & 4) ? hi.z() : lo.z());
  m.F.resize(12, 3);
  m.F << 0, 2, 1, 1, 2, 3,  // z = lo
      4, 5, 6, 5, 7, 6,     // z = hi
      0, 1, 4, 1, 5, 4,     // y = lo
      2, 6, 3, 3, 6, 7,     // y = hi
      0, 4, 2, 2, 4, 6,     // x = lo
      1, 3, 5, 3, 7, 5;     // x = hi
  return m;
}

HexMesh unit_hex() { return hex_grid(1); }

HexMesh hex_grid(int n) {
  HexMesh m;
  const int p = n + 1;
  m.V.resize(p * p * p, 3);
  auto id = [p](int i, int j, int k) { return i + p * (j + p * k); };
  for (int k = 0; k < p; ++k)
    for (int j = 0; j < p; ++j)
      for (int i = 0; i < p; ++i) m.V.row(id(i, j, k)) << i, j, k;
  m.H.resize(n * n * n, 8);
  int h = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        m.H.row(h++) << id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k), id(i, j, k + 1),
            id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1);
  return m;
}

HexMesh hex_ball(int n) {
  HexMesh m = hex_grid(n);
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
    const Eigen::RowVector3d x = m.V.row(v) - Eigen::RowVector3d::Constant(n / 2.0);
    m.V.row(v) = x.norm() > 0 ? Eigen::RowVector3d(x * (x.lpNorm<Eigen::Infinity>() / x.norm())) : x;
  }
  return m;
}

TriMesh sphere_surface(int subdivisions, double r) {
  TriMesh m;
  m.V.resize(6, 3);
  m.V << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1;
  m.F.resize(8, 3);
  m.F << 0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5;
  for (int s = 0; s < subdivisions; ++s) {
    const Eigen::Index before = m.V.rows();
    m = midpoint_subdivision(m);
    for (Eigen::Index v = before; v < m.V.rows(); ++v)  // the midpoints onto the sphere
      m.V.row(v) = Eigen::Vector3d(m.V.row(v).transpose()).normalized().transpose();
  }
  m.V *= r;
  return m;
}

TriMesh torus_surface(int n, int m, double R, double r) {
  TriMesh t;
  t.V.resize(n * m, 3);
  t.F.resize(2 * n * m, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * M_PI * i / n, v = 2 * M_PI * j / m;
      t.V.row(i * m + j) << (R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v);
    }
  int f = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const int a = i * m + j, b = ((i + 1) % n) * m + j, c = ((i + 1) % n) * m + (j + 1) % m, d = i * m + (j + 1) % m;
      t.F.row(f++) << a, b, c;
      t.F.row(f++) << a, c, d;
    }
  return t;
}

RunResult run_polyhex(const std::string& args) {
  const std::string dir = POLYHEX_TEST_TMP;
  fs::create_directories(dir);
  static int counter = 0;
  const std::string tag = dir + "/run" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
  const std::string cmd = std::string("'") + POLYHEX_BINARY + "' " + args + " </dev/null >" + tag + ".out 2>" + tag + ".err";
  const int status = std::system(cmd.c_str());
  RunResult r{WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0),
              read_file(tag + ".out"), read_file(tag + ".err")};
  fs::remove(tag + ".out");
  fs::remove(tag + ".err");
  return r;
}

}  // namespace polyhex::test
