#include "tread/eval/Confusion.hpp"

#include <limits>

namespace tread {
namespace {
double ratio(int64_t num, int64_t den) {
  return den > 0 ? static_cast<double>(num) / static_cast<double>(den)
                 : std::numeric_limits<double>::quiet_NaN();
}
}  // namespace

void Confusion::add(TruthLabel truth, PredictedLabel predicted) {
  if (truth == TruthLabel::Ignored) return;
  const bool trav = truth == TruthLabel::Traversable;
  switch (predicted) {
    case PredictedLabel::Traversable:
      ++(trav ? tp : fp);
      break;
    case PredictedLabel::Obstacle:
      ++(trav ? fn : tn);
      break;
    case PredictedLabel::Unknown:
      ++(trav ? unknown_traversable : unknown_obstacle);
      break;
  }
}

void Confusion::addLost(TruthLabel truth) {
  if (truth == TruthLabel::Traversable) ++lost_traversable;
  if (truth == TruthLabel::Obstacle) ++lost_obstacle;
}

Confusion& Confusion::operator+=(const Confusion& o) {
  tp += o.tp;
  fn += o.fn;
  fp += o.fp;
  tn += o.tn;
  unknown_traversable += o.unknown_traversable;
  unknown_obstacle += o.unknown_obstacle;
  lost_traversable += o.lost_traversable;
  lost_obstacle += o.lost_obstacle;
  return *this;
}

double Confusion::precision() const {
  return ratio(tp, tp + fp);
}
double Confusion::recall() const {
  return ratio(tp, tp + fn + lost_traversable);
}
double Confusion::specificity() const {
  return ratio(tn, tn + fp + lost_obstacle);
}
double Confusion::accuracy() const {
  return ratio(tp + tn, tp + fn + fp + tn + lost_traversable + lost_obstacle);
}
double Confusion::balancedAccuracy() const {
  return 0.5 * (recall() + specificity());
}
double Confusion::coverage() const {
  return ratio(tp + fn + fp + tn, scored());
}

}  // namespace tread
