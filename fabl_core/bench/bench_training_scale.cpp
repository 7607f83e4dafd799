// Training at scale: fit_fabl's time and peak memory against the number of sequences n, at NTU RGB+D's
// shape (25 joints, c = 60 classes, d = 2800 features: 4 modalities x 25 joints x 28). The features are
// synthetic, drawn per class: each class moves 6 of the 25 joints (its own mean on their features), every
// sample adds a shared 40-dimensional motion (correlated features, as real ones are) and noise; 3000 held-out
// samples give the test accuracy. Each case
// runs in a child process of its own, so that its peak RSS (getrusage) is its own.
//
// Usage: bench_training_scale [--n 160,1000,5000,20000,50000] [--forms automatic|samples|features|both]
//        [--threads T] [--max-iterations N] [--json]
// "both" runs each form where its memory estimate fits in half the machine's memory, and the automatic one.

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <random>
#include <sstream>
#include <thread>
#include <string>
#include <vector>

#include "fabl_core/learning/fabl_solver.hpp"

namespace
{

constexpr int kJoints = 25, kModalities = 4, kPerCell = 28, kClasses = 60;

struct Case
{
  long n;
  fabl_core::SolveForm form;
  int threads;
};

struct Result
{
  double generate_s{0}, fit_s{0};
  long peak_rss_kib{0};
  int iterations{0};
  int converged{0};
  int form{0};
  double test_accuracy{0};
};

fabl_core::GroupStructure groups()
{
  fabl_core::GroupStructure g;
  g.modality_count = kModalities;
  g.joint_count = kJoints;
  for (int m = 0; m < kModalities; ++m) {
    for (int j = 0; j < kJoints; ++j) {
      for (int k = 0; k < kPerCell; ++k) {
        g.modality_of.push_back(m);
        g.joint_of.push_back(j);
      }
    }
  }
  return g;
}

Result run_case(const Case & c, int max_iterations)
{
  Result r;
  const auto t0 = std::chrono::steady_clock::now();
  const auto g = groups();
  const Eigen::Index d = g.dimension();
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  std::uniform_int_distribution<int> joint(0, kJoints - 1);
  // Class means: 6 joints of each class carry its signal, in every modality.
  Eigen::MatrixXd means = Eigen::MatrixXd::Zero(d, kClasses);
  for (int cl = 0; cl < kClasses; ++cl) {
    for (int k = 0; k < 6; ++k) {
      const int j = joint(rng);
      for (int m = 0; m < kModalities; ++m) {
        for (int f = 0; f < kPerCell; ++f) {means((m * kJoints + j) * kPerCell + f, cl) = 0.15 * normal(rng);}
      }
    }
  }
  Eigen::MatrixXd basis(d, 40);
  for (Eigen::Index i = 0; i < basis.size(); ++i) {basis.data()[i] = 0.3 * normal(rng);}
  Eigen::MatrixXd X(d, c.n);
  std::vector<int> labels(static_cast<std::size_t>(c.n));
  Eigen::VectorXd z(40);
  for (Eigen::Index s = 0; s < c.n; ++s) {
    labels[static_cast<std::size_t>(s)] = static_cast<int>(s % kClasses);
    for (int k = 0; k < 40; ++k) {z(k) = normal(rng);}
    X.col(s) = means.col(labels[static_cast<std::size_t>(s)]) + basis * z;
    for (Eigen::Index i = 0; i < d; ++i) {X(i, s) += normal(rng);}
  }
  const Eigen::MatrixXd Y = fabl_core::one_hot(labels, kClasses);
  const auto t1 = std::chrono::steady_clock::now();
  fabl_core::SolverSettings s;   // the defaults, as fabl train uses them
  s.form = c.form;
  s.threads = c.threads;
  s.max_iterations = max_iterations;
  const auto fit = fabl_core::fit_fabl(X, Y, g, s);
  const auto t2 = std::chrono::steady_clock::now();
  // Held-out samples of the same classes: the fit learned the classes, not the samples.
  constexpr int kTest = 3000;
  long correct = 0;
  Eigen::VectorXd x(d);
  for (int s = 0; s < kTest; ++s) {
    for (int k = 0; k < 40; ++k) {z(k) = normal(rng);}
    x = means.col(s % kClasses) + basis * z;
    for (Eigen::Index i = 0; i < d; ++i) {x(i) += normal(rng);}
    Eigen::Index best = 0;
    (fit.weights.transpose() * x + fit.bias).maxCoeff(&best);
    correct += best == s % kClasses;
  }
  r.generate_s = std::chrono::duration<double>(t1 - t0).count();
  r.fit_s = std::chrono::duration<double>(t2 - t1).count();
  r.iterations = fit.iterations;
  r.converged = fit.converged;
  r.form = static_cast<int>(fit.form);
  r.test_accuracy = 100.0 * static_cast<double>(correct) / kTest;
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  r.peak_rss_kib = u.ru_maxrss;
  return r;
}

/// Runs the case in a child; its result comes back through a pipe.
bool run_in_child(const Case & c, int max_iterations, Result & out)
{
  int fds[2];
  if (::pipe(fds) != 0) {return false;}
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    const Result r = run_case(c, max_iterations);
    const auto written = ::write(fds[1], &r, sizeof(r));
    ::_exit(written == static_cast<ssize_t>(sizeof(r)) ? 0 : 1);
  }
  ::close(fds[1]);
  const auto got = ::read(fds[0], &out, sizeof(out));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return got == static_cast<ssize_t>(sizeof(out)) && WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

std::vector<long> parse_list(const std::string & text)
{
  std::vector<long> out;
  std::stringstream ss(text);
  for (std::string t; std::getline(ss, t, ','); ) {out.push_back(std::stol(t));}
  return out;
}

}  // namespace

int main(int argc, char ** argv)
{
  std::vector<long> ns = {160, 1000, 5000, 20000, 50000};
  std::string forms = "automatic";
  int threads = 0, max_iterations = 50;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
        if (i + 1 >= argc) {std::fprintf(stderr, "bench_training_scale: %s needs a value\n", a.c_str()); std::exit(2);}
        return argv[++i];
      };
    if (a == "--n") {ns = parse_list(value());}
    else if (a == "--forms") {forms = value();}
    else if (a == "--threads") {threads = std::stoi(value());}
    else if (a == "--max-iterations") {max_iterations = std::stoi(value());}
    else if (a == "--json") {json = true;}
    else if (a == "--help" || a == "-h") {
      std::printf("bench_training_scale [--n 160,1000,5000,20000,50000] [--forms automatic|samples|features|both] "
        "[--threads T (0: every core)] [--max-iterations N (50)] [--json]\n"
        "fit_fabl's time and peak RSS per n at d = 2800 (25 joints), c = 60, synthetic features; each case in a "
        "child process.\n");
      return 0;
    } else {
      std::fprintf(stderr, "bench_training_scale: unknown option %s (see --help)\n", a.c_str());
      return 2;
    }
  }
  const double budget = 0.5 * static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * static_cast<double>(::sysconf(_SC_PAGESIZE));
  const int t = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const auto d = static_cast<Eigen::Index>(kJoints * kModalities * kPerCell);
  if (!json) {
    std::printf("d = %ld, c = %d, %d threads, max %d iterations\n", static_cast<long>(d), kClasses, t, max_iterations);
    std::printf("%8s %-9s %-9s %9s %9s %6s %9s %10s %12s %10s\n", "n", "asked", "form", "gen (s)", "fit (s)", "iters", "s/iter",
      "peak RSS", "est. bytes", "test acc");
  }
  for (long n : ns) {
    std::vector<fabl_core::SolveForm> list;
    if (forms == "both") {
      for (auto f : {fabl_core::SolveForm::samples, fabl_core::SolveForm::features}) {
        if (fabl_core::solve_form_cost(f, n, d, kJoints * kModalities, kClasses, t).bytes <= budget) {list.push_back(f);}
      }
      list.push_back(fabl_core::SolveForm::automatic);
    } else {
      list.push_back(forms == "samples" ? fabl_core::SolveForm::samples :
        forms == "features" ? fabl_core::SolveForm::features : fabl_core::SolveForm::automatic);
    }
    for (auto f : list) {
      Result r;
      if (!run_in_child({n, f, threads}, max_iterations, r)) {
        std::fprintf(stderr, "bench_training_scale: n = %ld, form %s failed (out of memory?)\n", n, fabl_core::to_string(f));
        continue;
      }
      const auto used = static_cast<fabl_core::SolveForm>(r.form);
      const double est = fabl_core::solve_form_cost(used, n, d, kJoints * kModalities, kClasses, t).bytes;
      if (json) {
        std::printf("{\"n\": %ld, \"d\": %ld, \"classes\": %d, \"threads\": %d, \"asked\": \"%s\", \"form\": \"%s\", "
          "\"generate_s\": %.2f, \"fit_s\": %.2f, \"iterations\": %d, \"converged\": %s, \"peak_rss_mib\": %.0f, "
          "\"estimated_solver_mib\": %.0f, \"test_accuracy\": %.2f}\n", n, static_cast<long>(d), kClasses, t,
          fabl_core::to_string(f), fabl_core::to_string(used), r.generate_s, r.fit_s, r.iterations,
          r.converged ? "true" : "false", r.peak_rss_kib / 1024.0, est / (1 << 20), r.test_accuracy);
      } else {
        std::printf("%8ld %-9s %-9s %9.2f %9.2f %6d %9.2f %6.0f MiB %8.0f MiB %9.2f%%\n", n, fabl_core::to_string(f),
          fabl_core::to_string(used), r.generate_s, r.fit_s, r.iterations, r.fit_s / r.iterations, r.peak_rss_kib / 1024.0, est / (1 << 20),
          r.test_accuracy);
      }
      std::fflush(stdout);
    }
  }
  return 0;
}
