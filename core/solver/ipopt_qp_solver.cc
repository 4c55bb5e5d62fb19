#include "core/solver/ipopt_qp_solver.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <cmath>
#include <mutex>

#include "core/solver/qp_check.h"

namespace apfplan {
namespace {

// Ipopt reads |bound| >= 1e19 as "no bound" (nlp_lower_bound_inf / nlp_upper_bound_inf).
constexpr double kIpoptInf = 1e20;

double to_ipopt_bound(double b) { return std::clamp(b, -kIpoptInf, kIpoptInf); }

// Ipopt 3.11 calls MUMPS, whose sequential build keeps state in Fortran module variables and is
// not thread-safe: concurrent solves from several IpoptApplications crash or corrupt each other
// (coin-or/Ipopt issues #298 and #733; Ipopt serialises MUMPS itself only from 3.14 on). Sweeps
// run planners on many threads, so every Ipopt solve in the process takes this lock.
std::mutex& ipopt_mutex() {
  static std::mutex mutex;
  return mutex;
}

QpStatus map_status(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
      return QpStatus::kOptimal;
    case Ipopt::Infeasible_Problem_Detected:
      return QpStatus::kInfeasible;
    case Ipopt::Maximum_Iterations_Exceeded:
    case Ipopt::Maximum_CpuTime_Exceeded:
      return QpStatus::kMaxIterations;
    case Ipopt::Invalid_Problem_Definition:
    case Ipopt::Invalid_Number_Detected:
      return QpStatus::kInvalidInput;
    default:
      // Solved_To_Acceptable_Level (tolerance not reached), Restoration_Failed (decided by the
      // caller from the violation), Search_Direction_Becomes_Too_Small, Diverging_Iterates,
      // Not_Enough_Degrees_Of_Freedom (more equalities than free variables after fixing), ...
      return QpStatus::kNumericalError;
  }
}

/// The QP as an Ipopt TNLP: constraints g(x) = [A_eq x; A_in x] with g_l = [b_eq; in_lower],
/// g_u = [b_eq; in_upper]. Sign convention of Ipopt: grad f + J' lambda - z_L + z_U = 0, which
/// matches QpSolution (y positive when an upper side is active, z_box = z_U - z_L).
class QpTnlp final : public Ipopt::TNLP {
 public:
  QpTnlp(const QpProblem& problem, const QpWarmStart* warm_start, QpSolution& out)
      : p_(problem), warm_(warm_start), out_(out) {
    const auto append_rows = [this](const Eigen::SparseMatrix<double>& a, Eigen::Index offset) {
      for (Eigen::Index c = 0; c < a.outerSize(); ++c) {
        for (Eigen::SparseMatrix<double>::InnerIterator it(a, c); it; ++it) {
          jac_rows_.push_back(static_cast<Ipopt::Index>(it.row() + offset));
          jac_cols_.push_back(static_cast<Ipopt::Index>(it.col()));
          jac_vals_.push_back(it.value());
        }
      }
    };
    append_rows(p_.A_eq, 0);
    append_rows(p_.A_in, p_.A_eq.rows());
    for (Eigen::Index c = 0; c < p_.P.outerSize(); ++c) {
      for (Eigen::SparseMatrix<double>::InnerIterator it(p_.P, c); it; ++it) {
        if (it.row() < it.col()) continue;  // Ipopt takes the lower triangle
        hess_rows_.push_back(static_cast<Ipopt::Index>(it.row()));
        hess_cols_.push_back(static_cast<Ipopt::Index>(it.col()));
        hess_vals_.push_back(it.value());
      }
    }
  }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = static_cast<Ipopt::Index>(p_.num_variables());
    m = static_cast<Ipopt::Index>(p_.A_eq.rows() + p_.A_in.rows());
    nnz_jac_g = static_cast<Ipopt::Index>(jac_vals_.size());
    nnz_h_lag = static_cast<Ipopt::Index>(hess_vals_.size());
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    for (Ipopt::Index j = 0; j < n; ++j) {
      x_l[j] = to_ipopt_bound(p_.x_lower[j]);
      x_u[j] = to_ipopt_bound(p_.x_upper[j]);
    }
    const auto m_eq = static_cast<Ipopt::Index>(p_.A_eq.rows());
    for (Ipopt::Index r = 0; r < m_eq; ++r) g_l[r] = g_u[r] = p_.b_eq[r];
    for (Ipopt::Index r = m_eq; r < m; ++r) {
      g_l[r] = to_ipopt_bound(p_.in_lower[r - m_eq]);
      g_u[r] = to_ipopt_bound(p_.in_upper[r - m_eq]);
    }
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number* z_l, Ipopt::Number* z_u, Ipopt::Index m, bool init_lambda,
                          Ipopt::Number* lambda) override {
    const bool warm = has_warm_start();
    if (init_x) {
      for (Ipopt::Index j = 0; j < n; ++j) {
        if (warm) {
          x[j] = warm_->x[j];
        } else {
          // Inside finite bounds, else 0; Ipopt pushes it into the interior (bound_push).
          x[j] = std::clamp(0.0, p_.x_lower[j], p_.x_upper[j]);
        }
      }
    }
    if (init_z) {
      for (Ipopt::Index j = 0; j < n; ++j) {
        const double z = warm ? warm_->z_box[j] : 0.0;
        z_l[j] = std::max(-z, 0.0);
        z_u[j] = std::max(z, 0.0);
      }
    }
    if (init_lambda) {
      const auto m_eq = static_cast<Ipopt::Index>(p_.A_eq.rows());
      for (Ipopt::Index r = 0; r < m; ++r) {
        lambda[r] = !warm ? 0.0 : (r < m_eq ? warm_->y_eq[r] : warm_->y_in[r - m_eq]);
      }
    }
    return true;
  }

  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool /*new_x*/,
              Ipopt::Number& obj_value) override {
    obj_value = p_.objective(Eigen::Map<const Eigen::VectorXd>(x, n));
    return true;
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool /*new_x*/,
                   Ipopt::Number* grad_f) override {
    Eigen::Map<Eigen::VectorXd>(grad_f, n) = p_.P * Eigen::Map<const Eigen::VectorXd>(x, n) + p_.q;
    return true;
  }

  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool /*new_x*/, Ipopt::Index m,
              Ipopt::Number* g) override {
    const Eigen::Map<const Eigen::VectorXd> xv(x, n);
    Eigen::Map<Eigen::VectorXd> gv(g, m);
    const Eigen::Index m_eq = p_.A_eq.rows();
    if (m_eq > 0) gv.head(m_eq) = p_.A_eq * xv;
    if (p_.A_in.rows() > 0) gv.tail(p_.A_in.rows()) = p_.A_in * xv;
    return true;
  }

  bool eval_jac_g(Ipopt::Index /*n*/, const Ipopt::Number* /*x*/, bool /*new_x*/,
                  Ipopt::Index /*m*/, Ipopt::Index nele_jac, Ipopt::Index* i_row,
                  Ipopt::Index* j_col, Ipopt::Number* values) override {
    if (values == nullptr) {
      std::copy_n(jac_rows_.begin(), nele_jac, i_row);
      std::copy_n(jac_cols_.begin(), nele_jac, j_col);
    } else {
      std::copy_n(jac_vals_.begin(), nele_jac, values);
    }
    return true;
  }

  bool eval_h(Ipopt::Index /*n*/, const Ipopt::Number* /*x*/, bool /*new_x*/,
              Ipopt::Number obj_factor, Ipopt::Index /*m*/, const Ipopt::Number* /*lambda*/,
              bool /*new_lambda*/, Ipopt::Index nele_hess, Ipopt::Index* i_row, Ipopt::Index* j_col,
              Ipopt::Number* values) override {
    if (values == nullptr) {
      std::copy_n(hess_rows_.begin(), nele_hess, i_row);
      std::copy_n(hess_cols_.begin(), nele_hess, j_col);
    } else {
      for (Ipopt::Index k = 0; k < nele_hess; ++k) {
        values[k] = obj_factor * hess_vals_[static_cast<size_t>(k)];
      }
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn /*status*/, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* z_l, const Ipopt::Number* z_u, Ipopt::Index m,
                         const Ipopt::Number* /*g*/, const Ipopt::Number* lambda,
                         Ipopt::Number /*obj_value*/, const Ipopt::IpoptData* /*ip_data*/,
                         Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) override {
    out_.x = Eigen::Map<const Eigen::VectorXd>(x, n);
    out_.z_box =
        Eigen::Map<const Eigen::VectorXd>(z_u, n) - Eigen::Map<const Eigen::VectorXd>(z_l, n);
    const Eigen::Map<const Eigen::VectorXd> all(lambda, m);
    out_.y_eq = all.head(p_.A_eq.rows());
    out_.y_in = all.tail(p_.A_in.rows());
  }

  bool has_warm_start() const {
    const Eigen::Index n = p_.num_variables();
    return warm_ != nullptr && warm_->x.size() == n && warm_->z_box.size() == n &&
           warm_->y_eq.size() == p_.A_eq.rows() && warm_->y_in.size() == p_.A_in.rows() &&
           warm_->x.allFinite() && warm_->z_box.allFinite() && warm_->y_eq.allFinite() &&
           warm_->y_in.allFinite();
  }

 private:
  const QpProblem& p_;
  const QpWarmStart* warm_;
  QpSolution& out_;
  std::vector<Ipopt::Index> jac_rows_, jac_cols_, hess_rows_, hess_cols_;
  std::vector<double> jac_vals_, hess_vals_;
};

}  // namespace

struct IpoptQpSolver::Impl {
  SolverParams params;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  bool initialized = false;
};

IpoptQpSolver::IpoptQpSolver(const SolverParams& params) : impl_(std::make_unique<Impl>()) {
  impl_->params = params;
}

IpoptQpSolver::~IpoptQpSolver() {
  // The application owns MUMPS state, so it is released under the lock too.
  const std::lock_guard<std::mutex> lock(ipopt_mutex());
  impl_->app = nullptr;
}

QpSolution IpoptQpSolver::solve_checked(const QpProblem& problem, const QpWarmStart* warm_start) {
  QpSolution out;
  Ipopt::SmartPtr<QpTnlp> tnlp = new QpTnlp(problem, warm_start, out);
  const std::lock_guard<std::mutex> lock(ipopt_mutex());
  Impl& s = *impl_;
  if (!s.initialized) {
    s.app = IpoptApplicationFactory();
    s.app->Options()->SetIntegerValue("print_level", 0);
    s.app->Options()->SetStringValue("sb", "yes");
    // An empty file name: Initialize() would otherwise read ./ipopt.opt if one exists.
    if (s.app->Initialize("") != Ipopt::Solve_Succeeded) {
      s.app = nullptr;
      out.status = QpStatus::kNumericalError;
      return out;
    }
    s.initialized = true;
  }
  // Options persist on a reused IpoptApplication, so every option this class uses is set on
  // every solve (a warm solve must not leave warm_start_init_point on for the next cold one).
  Ipopt::OptionsList& o = *s.app->Options();
  const bool warm = tnlp->has_warm_start();
  o.SetIntegerValue("print_level", 0);
  o.SetStringValue("sb", "yes");
  o.SetStringValue("linear_solver", "mumps");
  o.SetStringValue("hessian_approximation", "exact");
  o.SetStringValue("hessian_constant", "yes");
  o.SetStringValue("jac_c_constant", "yes");
  o.SetStringValue("jac_d_constant", "yes");
  o.SetStringValue("fixed_variable_treatment", "make_parameter");
  // No relaxation of the bounds: the reference answer must satisfy them exactly, as the IPM does.
  o.SetNumericValue("bound_relax_factor", 0.0);
  o.SetStringValue("honor_original_bounds", "yes");
  o.SetNumericValue("tol", s.params.tolerance);
  o.SetIntegerValue("max_iter", s.params.max_iterations);
  o.SetStringValue("warm_start_init_point", warm ? "yes" : "no");
  o.SetNumericValue("warm_start_bound_push", 1e-6);
  o.SetNumericValue("warm_start_mult_bound_push", 1e-6);

  Ipopt::ApplicationReturnStatus status = Ipopt::Internal_Error;
  try {
    status = s.app->OptimizeTNLP(tnlp);
  } catch (...) {
    status = Ipopt::NonIpopt_Exception_Thrown;
  }
  out.status = map_status(status);
  Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = s.app->Statistics();
  if (Ipopt::IsValid(stats)) out.iterations = stats->IterationCount();

  if (out.x.size() != problem.num_variables() || !out.x.allFinite()) {
    if (out.status == QpStatus::kOptimal) out.status = QpStatus::kNumericalError;
    out.x = Eigen::VectorXd::Zero(problem.num_variables());
  }
  if (status == Ipopt::Restoration_Failed) {
    // The restoration phase minimises the constraint violation; with linear constraints that
    // problem is convex, so failing to reduce it means there is no feasible point nearby.
    const double scale = 1.0 + problem.b_eq.lpNorm<Eigen::Infinity>();
    if (qp_detail::constraint_violation(problem, out.x) > 1e-6 * scale) {
      out.status = QpStatus::kInfeasible;
    }
  }
  const auto zero_if_bad = [](Eigen::VectorXd& v, Eigen::Index size) {
    if (v.size() != size || !v.allFinite()) v = Eigen::VectorXd::Zero(size);
  };
  zero_if_bad(out.y_eq, problem.A_eq.rows());
  zero_if_bad(out.y_in, problem.A_in.rows());
  zero_if_bad(out.z_box, problem.num_variables());
  out.objective = problem.objective(out.x);
  return out;
}

}  // namespace apfplan
