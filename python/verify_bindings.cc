// m3po.verify: a finite instance as numpy arrays (bounds::SavedInstance),
// bounds::InstanceChecker on it in each time convention, and the JSON
// instance format of bounds/instance_io.h.
#include <pybind11/stl.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "bounds/instance_io.h"
#include "bounds/verifier.h"
#include "python/bindings.h"
#include "python/convert.h"
#include "python/record.h"

namespace m3po::python {
namespace {

namespace b = m3po::bounds;

// One convention's answer: the exact quantities and one row per (statement, form).
struct Check {
  std::string convention;
  b::ExactResult exact;
  std::vector<b::CheckRow> rows;
};

// A kernel given as p[s, a, s'] = p(s'|s, a), stored as FiniteMdp's (S x A*S)
// matrix: that is the same numbers in the same (C) order.
Eigen::MatrixXd Kernel(const py::handle& value, const char* name, long states, long actions) {
  const ForcedArray a = NumericArray(value, name, 3, 3, "a 3-D array (S, A, S) with p[s, a, s'] = p(s'|s, a)");
  if (a.shape(0) != states || a.shape(1) != actions || a.shape(2) != states) {
    throw std::invalid_argument(std::string(name) + " must have shape (S, A, S) = (" + std::to_string(states) + ", " +
                                std::to_string(actions) + ", " + std::to_string(states) + "), got (" +
                                std::to_string(a.shape(0)) + ", " + std::to_string(a.shape(1)) + ", " +
                                std::to_string(a.shape(2)) + ")");
  }
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      a.data(), states, actions * states);
}

py::array_t<double> KernelArray(const Eigen::MatrixXd& kernel, const b::FiniteMdp& mdp) {
  return ToArray(kernel).reshape({mdp.num_states(), mdp.num_actions(), mdp.num_states()});
}

b::SavedInstance MakeInstance(const py::object& p, const py::object& p_theta, const py::object& pi,
                              const py::object& pi_data, const py::object& r, const py::object& r_theta,
                              const py::object& mu0, double gamma, double k, double r_max, const std::string& theorem,
                              const std::string& form, const std::string& convention, double ratio) {
  b::SavedInstance saved;
  b::FiniteMdp& m = saved.instance.mdp;
  m.mu0 = Vector(mu0, "mu0");
  m.pi = Matrix(pi, "pi");
  m.pi_data = Matrix(pi_data, "pi_data");
  m.r = Matrix(r, "r");
  m.r_theta = Matrix(r_theta, "r_theta");
  m.p = Kernel(p, "p", m.mu0.size(), m.pi.cols());
  m.p_theta = Kernel(p_theta, "p_theta", m.mu0.size(), m.pi.cols());
  m.gamma = gamma;
  m.r_max = r_max;
  m.Validate();
  saved.instance.k = PositiveInteger("k", k);
  saved.theorem = theorem;
  saved.form = form;
  saved.convention = convention;
  saved.ratio = ratio;
  return saved;
}

// "all", one name, or a sequence of names, parsed by parse.
template <class T, class Parse>
std::vector<T> Selection(const py::object& value, const std::vector<T>& all, Parse parse) {
  if (py::isinstance<py::str>(value) && Text(value) == "all") return all;
  if (py::isinstance<py::str>(value) || py::isinstance<py::int_>(value)) return {parse(Text(value))};
  std::vector<T> out;
  for (const py::handle item : value) out.push_back(parse(Text(item)));
  return out;
}

py::dict CheckInstance(const b::SavedInstance& saved, const py::object& theorems, const py::object& forms,
                       const py::object& conventions) {
  // The CLI's selection rules: no (statement, form) pair at all is an error.
  b::VerifierSettings selection;
  selection.statements = Selection(theorems, b::AllStatements(), b::ParseStatement);
  selection.forms = Selection(forms, b::AllForms(), b::ParseForm);
  selection.Validate();
  const std::vector<b::Convention> chosen =
      Selection(conventions, std::vector<b::Convention>{b::Convention::kPaper, b::Convention::kStandard},
                b::ParseConvention);
  py::dict out;
  b::InstanceChecker checker;
  for (b::Convention convention : chosen) {
    Check check;
    check.convention = b::ToString(convention);
    {
      py::gil_scoped_release unlocked;  // Pure C++ on copies: other Python threads may run.
      checker.Check(saved.instance, convention, selection.statements, selection.forms, &check.rows);
      check.exact = checker.exact();
    }
    const py::str key(check.convention);
    out[key] = py::cast(std::move(check));
  }
  return out;
}

// I/O failures are OSError in Python; the library reports them as runtime_error.
template <class F>
auto FileOperation(F&& f) {
  try {
    return f();
  } catch (const std::runtime_error& e) {
    PyErr_SetString(PyExc_OSError, e.what());
    throw py::error_already_set();
  }
}

const char* kInstanceDoc = R"(A finite MDP with a model of it, two policies, two rewards and a branch length k.

Keyword arguments (S states, A actions):
    p, p_theta: (S, A, S) true and model kernels, p[s, a, s'] = p(s'|s, a);
    pi, pi_data: (S, A) current policy pi(a|s) and data-collection policy pi_D(a|s);
    r, r_theta: (S, A) true and model rewards;
    mu0: (S) initial state distribution;
    gamma: discount in [0, 1); k: branch length, an integer >= 1;
    r_max: reward bound of Definition 3, >= max |r| (0 = use max |r|);
    theorem, form, convention, ratio: what the instance was saved as a
        counterexample to ("" when it is not one), as in the JSON format.
Validated on construction (bounds::FiniteMdp::Validate): probabilities in [0, 1]
whose rows sum to 1 within 1e-9, matching shapes; ValueError names the field and entry.)";

const char* kCheckDoc = R"(Checks every statement's inequality exactly on one instance.

instance: an Instance. theorems: "all" (default), one name (as m3po.bounds.THEOREMS) or a
list. forms: "all" (default), "published", "series", "tight" or a list. conventions: the
time conventions, default ("paper", "standard"): "paper" is Appendix A.7's
a_{t+1} ~ pi(.|s_t), "standard" is a_t ~ pi(.|s_t).

Returns a dict from convention to Check: Check.exact holds the exact returns and errors
(eps_m, eps_m', eps_pi, eps_r as certified suprema over t), Check.rows one Row per
(statement, form) with the true gap E_model - E_true the statement bounds, the bound C at
the exact errors, their ratio and whether it is violated. The same rows as
`m3po verify --instance FILE --json`.)";

}  // namespace

void BindVerify(py::module_& m) {
  Record<b::SavedInstance>(m, "Instance", kInstanceDoc)
      .Property("p", [](const b::SavedInstance& s) { return KernelArray(s.instance.mdp.p, s.instance.mdp); },
                "(S, A, S) true kernel, p[s, a, s'] = p(s'|s, a).", false)
      .Property("p_theta",
                [](const b::SavedInstance& s) { return KernelArray(s.instance.mdp.p_theta, s.instance.mdp); },
                "(S, A, S) model kernel.", false)
      .Property("pi", [](const b::SavedInstance& s) { return ToArray(s.instance.mdp.pi); },
                "(S, A) current policy pi(a|s).", false)
      .Property("pi_data", [](const b::SavedInstance& s) { return ToArray(s.instance.mdp.pi_data); },
                "(S, A) data-collection policy pi_D(a|s).", false)
      .Property("r", [](const b::SavedInstance& s) { return ToArray(s.instance.mdp.r); }, "(S, A) true reward.",
                false)
      .Property("r_theta", [](const b::SavedInstance& s) { return ToArray(s.instance.mdp.r_theta); },
                "(S, A) model reward.", false)
      .Property("mu0", [](const b::SavedInstance& s) { return ToArray(s.instance.mdp.mu0); },
                "(S) initial state distribution.", false)
      .Property("num_states", [](const b::SavedInstance& s) { return s.instance.mdp.num_states(); }, "S.")
      .Property("num_actions", [](const b::SavedInstance& s) { return s.instance.mdp.num_actions(); }, "A.")
      .Property("gamma", [](const b::SavedInstance& s) { return s.instance.mdp.gamma; }, "Discount.")
      .Property("k", [](const b::SavedInstance& s) { return s.instance.k; }, "Branch length.")
      .Property("r_max", [](const b::SavedInstance& s) { return s.instance.mdp.r_max; },
                "Reward bound (0 = max |r|).")
      .Field("theorem", &b::SavedInstance::theorem, "Statement it was saved as a counterexample to, or \"\".")
      .Field("form", &b::SavedInstance::form, "Form it was saved for, or \"\".")
      .Field("convention", &b::SavedInstance::convention, "Convention it was saved for, or \"\".")
      .Field("ratio", &b::SavedInstance::ratio, "(gap - tolerance) / bound when saved.")
      .Done()
      .def(py::init(&MakeInstance), py::kw_only(), py::arg("p"), py::arg("p_theta"), py::arg("pi"),
           py::arg("pi_data"), py::arg("r"), py::arg("r_theta"), py::arg("mu0"), py::arg("gamma"), py::arg("k"),
           py::arg("r_max") = 0.0, py::arg("theorem") = "", py::arg("form") = "", py::arg("convention") = "",
           py::arg("ratio") = 0.0);

  Record<b::ExactResult>(m, "Exact", "Everything exact about one instance under one convention (bounds::ExactResult).")
      .Field("true_return", &b::ExactResult::true_return, "E_{pi,p}[R].")
      .Field("model_return", &b::ExactResult::model_return, "E_{pi,p_theta}[R], full model rollout (Theorem 1).")
      .Field("branched_return", &b::ExactResult::branched_return, "E_{D_model}[R], Eqs. 11-15.")
      .Field("branched_return_hat", &b::ExactResult::branched_return_hat, "E_{D_model}[R-hat] with r_theta, Eq. 32.")
      .Field("eps_m", &b::ExactResult::eps_m, "Definition 1, sup over t.")
      .Field("eps_m_prime", &b::ExactResult::eps_m_prime, "Theorem 3/5's model error under pi, sup over t.")
      .Field("eps_pi", &b::ExactResult::eps_pi, "Definition 2: max_s TV(pi_D(.|s), pi(.|s)).")
      .Field("eps_r", &b::ExactResult::eps_r, "Definition 4, sup over t.")
      .Field("r_max", &b::ExactResult::r_max, "The reward bound used.")
      .Property("eps_by_depth", [](const b::ExactResult& e) { return ToArray(e.eps_by_depth); },
                "E_1..E_k (pair errors by depth; empty unless a depth-aware statement was checked).")
      .Property("eps_by_step", [](const b::ExactResult& e) { return ToArray(e.eps_by_step); },
                "eps_m'(1..k) (per-step errors by depth; empty unless a depth-aware statement was checked).")
      .Field("eps_slack", &b::ExactResult::eps_slack, "Largest amount an error may exceed its supremum.")
      .Field("sup_steps", &b::ExactResult::sup_steps, "Steps run to certify the suprema.")
      .Field("horizon", &b::ExactResult::horizon, "Steps summed for the returns.")
      .Field("tail_bound", &b::ExactResult::tail_bound, "Bound on each return's omitted tail.")
      .Field("rounding_bound", &b::ExactResult::rounding_bound, "Floating-point slack of the returns.")
      .Property("l1_full", [](const b::ExactResult& e) { return ToArray(e.l1_full); },
                "Per step: sum_{s,a} |p_pi,t - p_pi,p_theta,t| (empty if only published forms were checked).", false)
      .Property("l1_branched", [](const b::ExactResult& e) { return ToArray(e.l1_branched); },
                "Per step: sum_{s,a} |p_pi,t - p^br_t| (empty if only published forms were checked).", false)
      .Done();

  Record<b::CheckRow>(m, "Row", "One (statement, form) on one instance (bounds::CheckRow).")
      .Property("theorem", [](const b::CheckRow& r) { return b::ToString(r.statement); }, "The statement.")
      .Property("form", [](const b::CheckRow& r) { return b::ToString(r.form); }, "The form.")
      .Field("gap", &b::CheckRow::gap, "E_model - E_true, the side the statement bounds (reward units).")
      .Field("bound", &b::CheckRow::bound, "C at the instance's exact errors.")
      .Field("ratio", &b::CheckRow::ratio, "(gap - tolerance) / bound; > 1 exactly when violated.")
      .Field("tolerance", &b::CheckRow::tolerance, "Truncation tails plus rounding (absolute).")
      .Field("violated", &b::CheckRow::violated, "gap > bound + tolerance.")
      .Field("max_step_ratio", &b::CheckRow::max_step_ratio, "Series/tight: worst per-step L1 ratio.")
      .Field("step_violations", &b::CheckRow::step_violations, "Series/tight: steps whose per-step bound failed.")
      .Field("first_step_violation", &b::CheckRow::first_step_violation, "First such t, or -1.")
      .Done();

  Record<Check>(m, "Check", "check's answer for one convention.")
      .Field("convention", &Check::convention, "\"paper\" or \"standard\".")
      .Field("exact", &Check::exact, "The exact returns and errors.")
      .Property("rows", [](const Check& c) { return py::cast(c.rows); }, "One Row per (statement, form).", false)
      .Done()
      .def(
          "row",
          [](const Check& c, const py::object& theorem, const std::string& form) {
            const b::Statement s = b::ParseStatement(Text(theorem));
            const b::Form f = b::ParseForm(form);
            for (const b::CheckRow& r : c.rows) {
              if (r.statement == s && r.form == f) return r;
            }
            throw std::invalid_argument("theorem " + b::ToString(s) + " form " + form + " was not checked");
          },
          "The Row of one theorem and form.", py::arg("theorem"), py::arg("form"));

  m.def("check", &CheckInstance, kCheckDoc, py::arg("instance"), py::arg("theorems") = "all",
        py::arg("forms") = "all", py::arg("conventions") = py::make_tuple("paper", "standard"));
  m.def(
      "load", [](const py::object& path) { return FileOperation([&] { return b::LoadInstance(PathText(path)); }); },
      "Reads an instance from the JSON format of `m3po verify --out` (docs/theory.md, \"JSON instance format\"). "
      "ValueError names the file and the key; OSError if it cannot be read.",
      py::arg("path"));
  m.def(
      "save",
      [](const b::SavedInstance& instance, const py::object& path) {
        FileOperation([&] { b::SaveInstance(instance, PathText(path)); });
      },
      "Writes instance as JSON (17 significant digits, so load returns it bit for bit), to a temporary "
      "name renamed over path. OSError if it cannot be written.",
      py::arg("instance"), py::arg("path"));
}

}  // namespace m3po::python
