// Copyright 2026 The pomcpe Authors.

#include "view/tree_format.h"

#include <algorithm>
#include <functional>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace pomcpe {
namespace {

namespace v1 = ::pomcpe::v1;

bool IsAction(const v1::TreeNode& n) { return n.kind() == v1::TreeNode::ACTION; }

// A name inside a double-quoted Graphviz label: quotes and backslashes
// escaped, control characters dropped.
std::string DotEscaped(const std::string& name) {
  std::string out;
  for (char c : name) {
    if (c == '"' || c == '\\') out.push_back('\\');
    if (static_cast<unsigned char>(c) >= 0x20) out.push_back(c);
  }
  return out;
}

std::string Describe(const v1::TreeNode& n) {
  if (IsAction(n)) {
    std::string text = absl::StrFormat("%s  n=%d  Q=%.3f", n.name(), n.visits(), n.q());
    if (n.dh() != 0 || n.max_dh() != 0 || n.entropy_term() != 0) {
      absl::StrAppendFormat(&text, "  DH=%.3f  maxDH=%.3f  entropy term=%.3f", n.dh(),
                            n.max_dh(), n.entropy_term());
    }
    return text;
  }
  const std::string name = n.parent() < 0 ? std::string("root") : "o=" + n.name();
  if (n.widened()) {
    // Weighted particles: their entropy is not kept; how much they are
    // worth is.
    return absl::StrFormat("%s  n=%d  particles=%d weighted (worth %.1f)", name, n.visits(),
                           n.particles(), n.effective_particles());
  }
  return absl::StrFormat("%s  n=%d  particles=%d  H=%.3f", name, n.visits(), n.particles(),
                         n.belief_entropy());
}

std::vector<std::vector<int>> Children(const v1::Tree& tree) {
  std::vector<std::vector<int>> children(tree.nodes_size());
  for (const v1::TreeNode& n : tree.nodes()) {
    if (n.parent() >= 0 && n.parent() < tree.nodes_size()) children[n.parent()].push_back(n.id());
  }
  return children;
}

}  // namespace

std::string TreeText(const v1::Tree& tree) {
  if (tree.nodes_size() == 0) return "(empty tree)\n";
  const std::vector<std::vector<int>> children = Children(tree);
  std::string out;
  std::function<void(int, int)> print = [&](int id, int indent) {
    absl::StrAppend(&out, std::string(2 * indent, ' '), IsAction(tree.nodes(id)) ? "a " : "b ",
                    Describe(tree.nodes(id)), "\n");
    for (int child : children[id]) print(child, indent + 1);
  };
  print(0, 0);
  absl::StrAppendFormat(&out, "%d of %d belief nodes shown%s\n",
                        std::count_if(tree.nodes().begin(), tree.nodes().end(),
                                      [](const v1::TreeNode& n) { return !IsAction(n); }),
                        tree.tree_nodes(), tree.truncated() ? " (cut at max_nodes)" : "");
  return out;
}

std::string TreeDot(const v1::Tree& tree) {
  std::string out = "digraph pomcpe_tree {\n  rankdir=LR;\n  node [fontname=\"Helvetica\", fontsize=10];\n";
  for (const v1::TreeNode& n : tree.nodes()) {
    std::string label;
    if (IsAction(n)) {
      label = absl::StrFormat("%s\\nn=%d Q=%.2f", DotEscaped(n.name()), n.visits(), n.q());
      if (n.entropy_term() != 0 || n.dh() != 0) {
        absl::StrAppendFormat(&label, "\\nDH=%.3f maxDH=%.3f\\nentropy term=%.2f", n.dh(),
                              n.max_dh(), n.entropy_term());
      }
      const int64_t parent_visits =
          n.parent() >= 0 ? std::max<int64_t>(tree.nodes(n.parent()).visits(), 1) : 1;
      const double share = static_cast<double>(n.visits()) / static_cast<double>(parent_visits);
      // Shaded: its observations are expected to lower the belief's entropy.
      absl::StrAppendFormat(&out, "  n%d [shape=box, penwidth=%.1f%s, label=\"%s\"];\n", n.id(),
                            1.0 + 4.0 * share,
                            n.dh() > 0 ? ", style=filled, fillcolor=\"#dbe9f6\"" : "", label);
    } else {
      label = absl::StrFormat("%s\\nn=%d H=%.2f",
                              n.parent() < 0 ? std::string("root") : DotEscaped(n.name()),
                              n.visits(), n.belief_entropy());
      absl::StrAppendFormat(&out, "  n%d [shape=ellipse, label=\"%s\"];\n", n.id(), label);
    }
    if (n.parent() >= 0) absl::StrAppendFormat(&out, "  n%d -> n%d;\n", n.parent(), n.id());
  }
  absl::StrAppend(&out, "}\n");
  return out;
}

}  // namespace pomcpe
