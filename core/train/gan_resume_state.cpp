#include "core/train/gan_resume_state.h"

#include <algorithm>
#include <sstream>

#include "core/io/comma_list.h"
#include "core/random/random.h"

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

const char* const kNetworks[] = {"generator", "critic", "auxiliary"};
const char* const kAuxiliaryWeights = "resume.auxiliary.";
const char* const kDraws = "resume.draws";
const char* const kSinceGenerator = "resume.critic_steps_since_generator";
const char* const kOrder = "resume.order";

// A non-negative count in metadata `key`; CheckpointError naming it otherwise.
int64_t count_in(const std::string& key, const std::string& text, const char* what) {
  try {
    std::size_t used = 0;
    const int64_t value = std::stoll(text, &used);
    if (used != text.size() || value < 0) throw std::invalid_argument("bad");
    return value;
  } catch (const std::exception&) {
    throw CheckpointError("metadata '" + key + "' is not " + what + ": '" + text + "'");
  }
}

// Network k's Adam state from `checkpoint`; false when it has none.
bool read_adam_state(const Checkpoint& checkpoint, int k, AdamState& state) {
  const std::string prefix = std::string("optimizer.") + kNetworks[k] + ".";
  for (const auto& [name, t] : checkpoint.tensors) {
    if (name.rfind(prefix + "m.", 0) == 0) state.first_moments.emplace_back(name.substr(prefix.size() + 2), t);
    if (name.rfind(prefix + "v.", 0) == 0) state.second_moments.emplace_back(name.substr(prefix.size() + 2), t);
  }
  const bool has_moments = !state.first_moments.empty() || !state.second_moments.empty();
  const auto steps = checkpoint.metadata.find(prefix + "steps");
  if (steps == checkpoint.metadata.end()) {
    if (has_moments) throw CheckpointError("optimizer moments without metadata '" + prefix + "steps'");
    return false;
  }
  state.steps = count_in(prefix + "steps", steps->second, "a step count");
  return true;
}

}  // namespace

void GanResumeState::append_to(Checkpoint& checkpoint) const {
  const AdamState* states[] = {&generator, &critic, &auxiliary};
  for (int k = 0; k < 3; ++k) {
    if (k == 2 && !has_auxiliary()) continue;
    const std::string prefix = std::string("optimizer.") + kNetworks[k] + ".";
    checkpoint.metadata[prefix + "steps"] = std::to_string(states[k]->steps);
    for (const auto& [name, t] : states[k]->first_moments) checkpoint.tensors.emplace_back(prefix + "m." + name, t);
    for (const auto& [name, t] : states[k]->second_moments) checkpoint.tensors.emplace_back(prefix + "v." + name, t);
  }
  for (const auto& [name, t] : auxiliary_weights) checkpoint.tensors.emplace_back(kAuxiliaryWeights + name, t);
  if (draws) {
    std::ostringstream text;
    text << *draws;
    checkpoint.metadata[kDraws] = text.str();
    checkpoint.metadata[kSinceGenerator] = std::to_string(critic_steps_since_generator);
    std::vector<std::string> indices;
    for (const int64_t i : order) indices.push_back(std::to_string(i));
    checkpoint.metadata[kOrder] = join_list(indices);
  }
}

GanResumeState GanResumeState::from_checkpoint(const Checkpoint& checkpoint) {
  GanResumeState out;
  const bool networks[] = {read_adam_state(checkpoint, 0, out.generator), read_adam_state(checkpoint, 1, out.critic)};
  if (networks[0] != networks[1] ||
      (networks[0] && (out.generator.first_moments.empty() || out.critic.first_moments.empty()))) {
    throw CheckpointError("the optimizer state covers only one of the two networks");
  }
  const std::string prefix = kAuxiliaryWeights;
  for (const auto& [name, t] : checkpoint.tensors) {
    if (name.rfind(prefix, 0) == 0) out.auxiliary_weights.emplace_back(name.substr(prefix.size()), t);
  }
  if (read_adam_state(checkpoint, 2, out.auxiliary) != out.has_auxiliary()) {
    throw CheckpointError("the auxiliary classifier's weights and optimizer state must come together");
  }
  const auto draws = checkpoint.metadata.find(kDraws);
  const auto since = checkpoint.metadata.find(kSinceGenerator);
  if ((draws == checkpoint.metadata.end()) != (since == checkpoint.metadata.end())) {
    throw CheckpointError(std::string("metadata '") + kDraws + "' and '" + kSinceGenerator + "' must come together");
  }
  if (draws != checkpoint.metadata.end()) {
    std::istringstream text(draws->second);
    Rng stream;
    if (!(text >> stream))
      throw CheckpointError(std::string("metadata '") + kDraws + "' is not a random stream's state");
    out.draws = stream;
    out.critic_steps_since_generator = count_in(kSinceGenerator, since->second, "a step count");
    const auto order = checkpoint.metadata.find(kOrder);
    if (order == checkpoint.metadata.end()) throw CheckpointError(std::string("metadata '") + kOrder + "' is missing");
    for (const std::string& index : split_commas(order->second))
      out.order.push_back(count_in(kOrder, index, "an index list"));
  }
  return out;
}

}  // namespace motion
