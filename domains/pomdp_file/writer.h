// Copyright 2026 The pomcpe Authors.
//
// Writes a model whose states, initial distribution and step outcomes can be
// listed (Model::enumerable()) as a `.pomdp` file that ParsePomdp reads back
// to the same probabilities and rewards. Terminal states, which the format
// does not have, become absorbing states with reward 0. The format makes the
// observation depend on (a, s') only; a model whose observation also depends
// on s is refused, as is one whose reward depends on anything but
// (a, s, s', o).

#ifndef POMCPE_DOMAINS_POMDP_FILE_WRITER_H_
#define POMCPE_DOMAINS_POMDP_FILE_WRITER_H_

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "pomcpe/model.h"

namespace pomcpe {

// The file's text; `header` goes into a comment at the top. FAILED_PRECONDITION
// for a model that cannot list its states or has more than `max_states`;
// INVALID_ARGUMENT for one the format cannot express.
absl::StatusOr<std::string> WritePomdp(const Model& model, absl::string_view header,
                                       int64_t max_states = int64_t{1} << 20);

}  // namespace pomcpe

#endif  // POMCPE_DOMAINS_POMDP_FILE_WRITER_H_
