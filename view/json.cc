// Copyright 2026 The pomcpe Authors.

#include "view/json.h"

#include "google/protobuf/util/json_util.h"

namespace pomcpe {

std::string ToJson(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.always_print_primitive_fields = true;
  options.preserve_proto_field_names = true;
  std::string json;
  (void)google::protobuf::util::MessageToJsonString(message, &json, options);
  return json;
}

}  // namespace pomcpe
