#include "acausim/engine/expr/NodeSearch.h"

namespace acausim {

bool NodeSearch::operator()(const Expression& e) {
  const ExpressionNode* root = e.get();
  if (const char* known = memo_.find(root)) return *known != 0;
  if (keepRoots_) roots_.push_back(e);
  frames_.clear();
  frames_.push_back({root, 0, false});
  bool result = false;
  while (!frames_.empty()) {
    Frame& frame = frames_.back();
    if (!frame.holds && frame.next < frame.node->arguments.size()) {
      const ExpressionNode* argument = frame.node->arguments[frame.next].get();
      if (const char* known = memo_.find(argument)) {
        frame.holds = *known != 0;
        ++frame.next;
      } else {
        frames_.push_back({argument, 0, false});
      }
      continue;
    }
    const bool holds = frame.holds || holds_(frame.node->operation);
    memo_.insert(frame.node, holds ? 1 : 0);
    frames_.pop_back();
    if (frames_.empty()) {
      result = holds;
    } else {
      Frame& parent = frames_.back();
      parent.holds = holds;
      ++parent.next;
    }
  }
  return result;
}

}  // namespace acausim
