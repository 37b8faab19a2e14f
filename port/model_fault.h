// Copyright 2026 The pomcpe Authors.
//
// A model is its user's code (a domain plugin): it may throw. An exception
// that leaves a thread's function ends the process, and with it every
// other tenant's sessions; one that reaches gRPC's handler loses its
// message. So every part that calls a model turns what it throws into a
// status at its own boundary: INTERNAL, naming the exception's type and
// its what() (quoted and cut, as client-visible text is), marked as a
// model fault so that the service names the domain and logs it at any
// verbosity.
//
// Catching covers C++ exceptions only. An abort, a segfault or a stack
// overflow in a plugin still ends the process (include/pomcpe/plugin.h).
//
// Header-only: the planner, the server, the experiment runner and the
// command-line client all use it.

#ifndef POMCPE_PORT_MODEL_FAULT_H_
#define POMCPE_PORT_MODEL_FAULT_H_

#include <cxxabi.h>

#include <cstdlib>
#include <exception>
#include <memory>
#include <string>
#include <type_traits>
#include <typeinfo>

#include "absl/status/status.h"
#include "absl/strings/cord.h"
#include "absl/strings/escaping.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "port/quote.h"
#include "port/status_reason.h"

namespace pomcpe {

inline constexpr absl::string_view kModelFaultPayload = "type.pomcpe.dev/model_fault";

// At most this many bytes of an exception's what() appear in a status.
inline constexpr size_t kQuotedWhatBytes = 256;

// `type`'s name as a person writes it ("std::runtime_error").
inline std::string TypeName(const std::type_info* type) {
  if (type == nullptr) return "an exception of unknown type";
  int failed = 0;
  std::unique_ptr<char, void (*)(void*)> name(
      abi::__cxa_demangle(type->name(), nullptr, nullptr, &failed), std::free);
  return failed == 0 && name != nullptr ? std::string(name.get()) : std::string(type->name());
}

// The status for `thrown` (non-null), which `during` ("a search",
// "preparing the real step") threw: INTERNAL "<during> threw <type>
// '<what>'", then "; <outcome>" when the caller says what became of its
// state.
inline absl::Status ModelFault(const std::exception_ptr& thrown, absl::string_view during,
                               absl::string_view outcome = "") {
  std::string what;
  std::string type;
  try {
    std::rethrow_exception(thrown);
  } catch (const std::exception& e) {
    type = TypeName(&typeid(e));
    absl::string_view text = e.what();
    what = absl::StrCat(" '", absl::CHexEscape(text.substr(0, kQuotedWhatBytes)), "'");
    if (text.size() > kQuotedWhatBytes) absl::StrAppend(&what, " (cut; ", text.size(), " bytes)");
  } catch (...) {
    type = TypeName(abi::__cxa_current_exception_type());
  }
  absl::Status status = absl::InternalError(absl::StrCat(
      during, " threw ", type, what, outcome.empty() ? "" : "; ", outcome));
  status.SetPayload(kModelFaultPayload, absl::Cord());
  return status;
}

// ModelFault for the exception being handled; call it in a catch block.
inline absl::Status CaughtModelFault(absl::string_view during, absl::string_view outcome = "") {
  return ModelFault(std::current_exception(), during, outcome);
}

inline bool IsModelFault(const absl::Status& status) {
  return status.GetPayload(kModelFaultPayload).has_value();
}

// `status` with `domain` named first, when it is a model fault that does
// not name it yet: "domain 'tiger': a search threw ...".
inline absl::Status NameDomain(const absl::Status& status, absl::string_view domain) {
  if (!IsModelFault(status) || domain.empty()) return status;
  const std::string prefix = absl::StrCat("domain ", Quote(domain), ": ");
  if (absl::StrContains(status.message(), prefix)) return status;
  return Rewrapped(status.code(), prefix, status);
}

// Runs `call`, which calls into a model and returns an absl::Status (or
// nothing); an exception from it becomes ModelFault(during).
template <typename Call>
absl::Status GuardModelCall(absl::string_view during, Call&& call) {
  try {
    if constexpr (std::is_void_v<decltype(call())>) {
      call();
      return absl::OkStatus();
    } else {
      return call();
    }
  } catch (...) {
    return CaughtModelFault(during);
  }
}

}  // namespace pomcpe

#endif  // POMCPE_PORT_MODEL_FAULT_H_
