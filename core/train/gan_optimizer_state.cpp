#include "core/train/gan_optimizer_state.h"

#include <algorithm>

namespace motion {

AdamState capture_adam_state(const Adam<float>& adam, const Module<float>& module) {
  const NamedTensors<float> params = module.named_parameters();
  if (params.size() != adam.first_moments().size()) {
    throw std::logic_error("capture_adam_state: the optimizer was not built on this module's parameters");
  }
  AdamState s;
  s.steps = adam.steps();
  for (std::size_t i = 0; i < params.size(); ++i) {
    s.first_moments.emplace_back(params[i].first, adam.first_moments()[i].clone());
    s.second_moments.emplace_back(params[i].first, adam.second_moments()[i].clone());
  }
  return s;
}

void restore_adam_state(const AdamState& state, const Module<float>& module, Adam<float>& adam) {
  const NamedTensors<float> params = module.named_parameters();
  if (params.size() != adam.first_moments().size()) {
    throw std::logic_error("restore_adam_state: the optimizer was not built on this module's parameters");
  }
  // Checked first, copied after: all or nothing.
  const auto find = [](const NamedTensors<float>& v, const std::string& name) -> const TensorF* {
    const auto it = std::find_if(v.begin(), v.end(), [&](const auto& e) { return e.first == name; });
    return it == v.end() ? nullptr : &it->second;
  };
  if (state.first_moments.size() != params.size() || state.second_moments.size() != params.size()) {
    throw CheckpointError("optimizer state has " + std::to_string(state.first_moments.size()) + " moments, the model " +
                          std::to_string(params.size()) + " parameters");
  }
  for (const auto& [name, p] : params) {
    for (const NamedTensors<float>* moments : {&state.first_moments, &state.second_moments}) {
      const TensorF* t = find(*moments, name);
      if (t == nullptr) throw CheckpointError("optimizer state lacks the moments of parameter '" + name + "'");
      if (t->shape() != p.shape()) {
        throw CheckpointError("optimizer moments of parameter '" + name + "' have the wrong shape");
      }
    }
  }
  for (std::size_t i = 0; i < params.size(); ++i) {
    const TensorF& m = *find(state.first_moments, params[i].first);
    const TensorF& v = *find(state.second_moments, params[i].first);
    std::copy_n(m.data(), m.numel(), adam.first_moments()[i].data());
    std::copy_n(v.data(), v.numel(), adam.second_moments()[i].data());
  }
  adam.set_steps(state.steps);
}

namespace {

const char* const kNetworks[] = {"generator", "critic"};

}  // namespace

void GanOptimizerState::append_to(Checkpoint& checkpoint) const {
  const AdamState* states[] = {&generator, &critic};
  for (int k = 0; k < 2; ++k) {
    const std::string prefix = std::string("optimizer.") + kNetworks[k] + ".";
    checkpoint.metadata[prefix + "steps"] = std::to_string(states[k]->steps);
    for (const auto& [name, t] : states[k]->first_moments) checkpoint.tensors.emplace_back(prefix + "m." + name, t);
    for (const auto& [name, t] : states[k]->second_moments) checkpoint.tensors.emplace_back(prefix + "v." + name, t);
  }
}

GanOptimizerState GanOptimizerState::from_checkpoint(const Checkpoint& checkpoint) {
  GanOptimizerState out;
  AdamState* states[] = {&out.generator, &out.critic};
  bool any = false;
  for (int k = 0; k < 2; ++k) {
    const std::string prefix = std::string("optimizer.") + kNetworks[k] + ".";
    const auto steps = checkpoint.metadata.find(prefix + "steps");
    for (const auto& [name, t] : checkpoint.tensors) {
      if (name.rfind(prefix + "m.", 0) == 0) states[k]->first_moments.emplace_back(name.substr(prefix.size() + 2), t);
      if (name.rfind(prefix + "v.", 0) == 0) states[k]->second_moments.emplace_back(name.substr(prefix.size() + 2), t);
    }
    const bool has_moments = !states[k]->first_moments.empty() || !states[k]->second_moments.empty();
    if (steps == checkpoint.metadata.end()) {
      if (has_moments) throw CheckpointError("optimizer moments without metadata '" + prefix + "steps'");
      continue;
    }
    any = true;
    try {
      std::size_t used = 0;
      states[k]->steps = std::stoll(steps->second, &used);
      if (used != steps->second.size() || states[k]->steps < 0) throw std::invalid_argument("bad");
    } catch (const std::exception&) {
      throw CheckpointError("metadata '" + prefix + "steps' is not a step count: '" + steps->second + "'");
    }
  }
  if (any && (out.generator.first_moments.empty() || out.critic.first_moments.empty())) {
    throw CheckpointError("the optimizer state covers only one of the two networks");
  }
  return out;
}

}  // namespace motion
