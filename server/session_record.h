// Copyright 2026 The pomcpe Authors.
//
// A session as a store holds it (proto/pomcpe/v1/session_record.proto):
// sealing and unsealing the two parts, and a planner's checkpoint to and
// from a SessionState.

#ifndef POMCPE_SERVER_SESSION_RECORD_H_
#define POMCPE_SERVER_SESSION_RECORD_H_

#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "google/protobuf/message_lite.h"
#include "planner/planner.h"
#include "pomcpe/v1/session_record.pb.h"

namespace pomcpe {

// `message` serialized with its SHA-256, as SealedRecord bytes.
std::string Seal(const google::protobuf::MessageLite& message);
// The message that `bytes` seal. DATA_LOSS naming `what` (e.g. "session
// X's state in sqlite:...") when the bytes are truncated, corrupt, or of
// another format.
absl::Status Unseal(absl::string_view bytes, absl::string_view what,
                    google::protobuf::MessageLite* message);

// One real step: the action and the observation (an index, or a vector
// model's values).
struct HistoryStep {
  int action = -1;
  Observation observation;

  bool operator==(const HistoryStep& other) const {
    return action == other.action && observation.index == other.observation.index &&
           observation.values == other.observation.values;
  }
};
using History = std::vector<HistoryStep>;  // every real step, in order

pomcpe::v1::SessionState StateOf(int steps, const History& history,
                                 const RootCheckpoint& checkpoint, bool terminal);
// The checkpoint a state holds; DATA_LOSS naming `what` when its parts do
// not fit together (the planner checks the particles against the model).
absl::StatusOr<RootCheckpoint> CheckpointOf(const pomcpe::v1::SessionState& state,
                                            absl::string_view what);
History HistoryOf(const pomcpe::v1::SessionState& state);

}  // namespace pomcpe

#endif  // POMCPE_SERVER_SESSION_RECORD_H_
