// The TrainEvent messages (and parts of them) the classifier and generator jobs both send.
#pragma once

#include <map>
#include <string>

#include "core/classify/promotion_gate.h"
#include "core/train/training_progress.h"
#include "motion/v1/motion.pb.h"

namespace motion::server {

inline void put_metrics(google::protobuf::Map<std::string, double>& out, const std::map<std::string, double>& in) {
  for (const auto& [k, v] : in) out[k] = v;
}

// TrainProgress of phase "train" for an epoch just finished.
inline v1::TrainEvent epoch_progress_event(const TrainingProgress& p) {
  v1::TrainEvent e;
  auto* out = e.mutable_progress();
  out->set_phase("train");
  out->set_epoch(static_cast<uint32_t>(p.epoch));
  out->set_epochs(static_cast<uint32_t>(p.epochs));
  out->set_step(p.step);
  out->set_elapsed_s(p.elapsed_s);
  out->set_eta_s(p.eta_s);
  out->set_ratio(p.epochs ? static_cast<double>(p.epoch) / p.epochs : 1.0);
  put_metrics(*out->mutable_metrics(), p.metrics);
  return e;
}

inline v1::TrainEvent started_event(const std::string& job_id, const std::string& model, std::size_t trials,
                                    std::size_t rejected) {
  v1::TrainEvent e;
  auto* s = e.mutable_started();
  s->set_job_id(job_id);
  s->set_model_name(model);
  s->set_trials(static_cast<uint32_t>(trials));
  s->set_rejected(static_cast<uint32_t>(rejected));
  return e;
}

// The promotion gate's decision as TrainFinished.gate (a generator's decision
// leaves the accuracies at -1: not measured).
inline void set_gate(v1::PromotionGate& out, const PromotionDecision& d) {
  out.set_passed(d.serve);
  out.set_forced(d.forced);
  out.set_reason(d.reason);
  out.set_serving_version(d.serving_version);
  out.set_candidate_accuracy(d.candidate_accuracy);
  out.set_serving_accuracy(d.serving_accuracy);
  out.set_tolerance(d.tolerance);
  out.set_reference(d.reference);
}

}  // namespace motion::server
