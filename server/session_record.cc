// Copyright 2026 The pomcpe Authors.

#include "server/session_record.h"

#include "absl/strings/str_cat.h"
#include "server/digest.h"

namespace pomcpe {


std::string Seal(const google::protobuf::MessageLite& message) {
  v1::SealedRecord sealed;
  message.SerializeToString(sealed.mutable_payload());
  sealed.set_sha256(Sha256(sealed.payload()));
  return sealed.SerializeAsString();
}

absl::Status Unseal(absl::string_view bytes, absl::string_view what,
                    google::protobuf::MessageLite* message) {
  v1::SealedRecord sealed;
  if (!sealed.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) {
    return absl::DataLossError(absl::StrCat(what, " is not a sealed record (", bytes.size(),
                                            " bytes): truncated or corrupt"));
  }
  // A truncation at a field boundary parses; the checksum does not match.
  if (sealed.sha256() != Sha256(sealed.payload())) {
    return absl::DataLossError(absl::StrCat(what, " fails its checksum: corrupt or truncated"));
  }
  if (!message->ParseFromString(sealed.payload())) {
    return absl::DataLossError(absl::StrCat(what, " does not parse"));
  }
  return absl::OkStatus();
}

v1::SessionState StateOf(int steps, const History& history, const RootCheckpoint& checkpoint,
                         bool terminal) {
  v1::SessionState state;
  state.set_format(1);
  state.set_steps(steps);
  for (const HistoryStep& h : history) {
    v1::SessionStep* step = state.add_history();
    step->set_action(h.action);
    step->set_observation(h.observation.index);
    for (double v : h.observation.values) step->add_observation_values(v);
  }
  state.mutable_states()->Reserve(static_cast<int>(checkpoint.particles.size()));
  state.mutable_counts()->Reserve(static_cast<int>(checkpoint.particles.size()));
  for (const ParticleCounts::Entry& e : checkpoint.particles) {
    state.add_states(e.state);
    state.add_counts(e.count);
  }
  state.set_rollout_memory(checkpoint.memory);
  for (uint64_t word : checkpoint.rng) state.add_rng(word);
  state.set_terminal(terminal);
  return state;
}

absl::StatusOr<RootCheckpoint> CheckpointOf(const v1::SessionState& state,
                                            absl::string_view what) {
  if (state.format() != 1) {
    return absl::DataLossError(absl::StrCat(what, " has format ", state.format(),
                                            "; this server reads format 1"));
  }
  if (state.states_size() != state.counts_size() || state.rng_size() != 4 ||
      state.history_size() != state.steps() || state.steps() < 0) {
    return absl::DataLossError(absl::StrCat(what, "'s parts do not fit together"));
  }
  RootCheckpoint checkpoint;
  checkpoint.particles.reserve(state.states_size());
  for (int i = 0; i < state.states_size(); ++i) {
    checkpoint.particles.push_back({state.states(i), state.counts(i)});
  }
  checkpoint.memory = state.rollout_memory();
  for (int i = 0; i < 4; ++i) checkpoint.rng[i] = state.rng(i);
  return checkpoint;
}

History HistoryOf(const v1::SessionState& state) {
  History history;
  history.reserve(state.history_size());
  for (const v1::SessionStep& step : state.history()) {
    history.push_back(HistoryStep{
        step.action(),
        Observation{step.observation(), {step.observation_values().begin(),
                                         step.observation_values().end()}}});
  }
  return history;
}

}  // namespace pomcpe
