// Copyright 2026 The pomcpe Authors.
//
// The JSON form of every message the tools print with --json: one line,
// protobuf's JSON printer, field names as in the .proto, every field
// printed (a zero too, so that a reader finds every key).

#ifndef POMCPE_VIEW_JSON_H_
#define POMCPE_VIEW_JSON_H_

#include <string>

#include "google/protobuf/message.h"

namespace pomcpe {

std::string ToJson(const google::protobuf::Message& message);

}  // namespace pomcpe

#endif  // POMCPE_VIEW_JSON_H_
