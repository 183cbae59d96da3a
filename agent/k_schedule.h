// Rollout-length schedules: the k of Algorithm 2, line 8, per epoch, and the
// share of D_model in the policy's batches (D_mix of Eq. 38).
#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "agent/estimates.h"
#include "bounds/choose_k.h"
#include "bounds/theorems.h"

namespace m3po::agent {

// What an epoch uses, and why (progress.csv's k_reason, bound and vacuous; docs/logs.md).
struct KDecision {
  int k = 1;                   // Branch length, >= 1.
  double model_weight = 1.0;   // E_k[k = 1] of Eq. 38: weight of D_model in D_mix, in [0, 1].
  // One word, no comma: schedule (fixed, linear, m3po-h), chosen (the bound's argmin), or why a
  // bound schedule kept the previous k: not-due (not a re-choice epoch), not-ready (an estimate
  // is nan), vacuous (the bound at every k is at or above the trivial bound), no-signal
  // (eps_pi and eps_m' within their standard errors of the last epoch's).
  std::string reason = "schedule";
  double discrepancy = kNotMeasured;  // The bound's smallest C over k, when it was evaluated.
  double trivial = kNotMeasured;      // bounds::TrivialBound of its inputs, when evaluated.
  bool vacuous = false;               // discrepancy >= trivial (bounds::IsVacuous).
};

// One of:
//   fixed:K            k = K every epoch.
//   linear:x,y,a,b     Table 1: k = floor(min(max(x + (e-a)/(b-a) (y-x), x), y)),
//                      x <= y, a < b (floor as in MBPO's int()).
//   m3po-h:a,b         A.16: k = 1 and model_weight = min(max(1 - (e-a)/(b-a), 0), 1)
//                      (Table 3 prints min(max(., 1), 0), which is 0 for every e; the
//                      text says "linearly reduce from 1 to 0", which this is), a < b.
//   bound[:theorem=3|7|depth,form=tight,kmax=N,every=E]
//                      bounds::ChooseK on the latest estimates, re-chosen every E
//                      epochs (default theorem 3, form tight, kmax 25, every 1);
//                      theorem=depth: bounds::ChooseKDepthAware on eps_pi and the
//                      per-depth errors E_1..E_kmax (form series or tight).
// Every schedule but m3po-h has model_weight 1.
class KSchedule {
 public:
  enum class Kind { kFixed, kLinear, kM3poH, kBound };

  // Parses spec; throws std::invalid_argument naming the spec and the
  // offending part, with the accepted grammar.
  static KSchedule Parse(const std::string& spec);

  Kind kind() const { return kind_; }
  bool NeedsEstimates() const { return kind_ == Kind::kBound; }
  // The bound schedule's theorem (Theorem 7 also needs eps_r and r_max).
  bounds::Theorem theorem() const { return theorem_; }
  // theorem=depth: the depth-aware discrepancy (needs eps_m_prime_by_depth).
  bool depth_aware() const { return depth_aware_; }
  // The largest k this schedule can return (for buffer sizes).
  int MaxK() const;
  // Canonical spec (Parse(ToString()) gives the same schedule).
  std::string ToString() const;

  // k and D_mix weight at epoch e >= 0. The bound schedule needs est with
  // the estimates Ready checks (gamma is the discount of its bound), else it
  // throws std::invalid_argument naming the missing estimate; it re-chooses
  // when e % every == 0 and otherwise returns previous_k.
  KDecision At(int epoch, const Estimates* est = nullptr, double gamma = kNotMeasured, int previous_k = 1) const;
  // Whether est holds what At needs: finite eps_pi and eps_m_prime (and eps_r,
  // r_max for theorem 7; at least kmax per-depth errors, all finite, for theorem=depth).
  // Always true for the schedules that need no estimates.
  bool Ready(const Estimates& est) const;
  // The trainer's choice, with its reason. Schedules without estimates: At.
  // The bound schedule keeps the previous k (clamped to [1, MaxK()], weight 1)
  // unless the epoch is a re-choice epoch, est is Ready, the bound's smallest
  // C is below the trivial bound (not vacuous), and, when last (the previous
  // epoch's estimates) is given, eps_pi or eps_m' moved by more than its
  // standard error since then (a nan on either side counts as moved); then it
  // takes the bound's argmin. Without signal a re-chosen k would follow noise.
  // The trainer starts at k = 1.
  KDecision Decide(int epoch, const Estimates& est, double gamma, int previous_k,
                   const Estimates* last = nullptr) const;

 private:
  // The bound's choice on est (finite where Ready requires), validated.
  bounds::KChoice Choose(const Estimates& est, double gamma) const;

  Kind kind_ = Kind::kFixed;
  int fixed_k_ = 1;
  double x_ = 1, y_ = 1, a_ = 0, b_ = 1;
  bounds::Theorem theorem_ = bounds::Theorem::kT3;
  bool depth_aware_ = false;
  bounds::Form form_ = bounds::Form::kTight;
  int k_max_ = 25;
  int every_ = 1;
};

}  // namespace m3po::agent
