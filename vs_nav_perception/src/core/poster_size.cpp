#include "vs_nav_perception/poster_size.h"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace vs_nav_perception {

std::string validate(const PosterSizeParams& p) {
  std::ostringstream os;
  os << validate(p.structure);
  if (!(p.tolerance > 0 && p.tolerance < 1)) os << "size tolerance must be in (0, 1); ";
  if (!(p.max_sigma > 0 && p.max_sigma < p.tolerance)) os << "size max_sigma must be in (0, tolerance); ";
  if (!(p.given_sigma > 0)) os << "size given_sigma must be > 0; ";
  if (p.persist < 1) os << "size persist must be >= 1; ";
  if (!(p.view_margin >= 0)) os << "size view_margin must be >= 0 px; ";
  return os.str();
}

const char* toString(SizeSource s) {
  switch (s) {
    case SizeSource::kUnknown: return "unknown";
    case SizeSource::kGiven: return "given";
    case SizeSource::kMeasured: return "measured";
    case SizeSource::kCorrected: return "given, corrected by the measurement";
  }
  return "?";
}

PosterSize::PosterSize(const std::optional<Vec2>& given, const PosterSizeParams& p)
    : p_(p), given_(given), structure_(p.structure) {
  const std::string err = validate(p_);
  if (!err.empty()) throw std::invalid_argument("bad poster size parameters: " + err);
  if (given_) {
    if (!(given_->x() > 0) || !(given_->y() > 0) || !given_->allFinite())
      throw std::invalid_argument("the poster's size must be two lengths > 0 m");
    model_ = PosterModel::rectangle(given_->x(), given_->y());
    source_ = SizeSource::kGiven;
    sigma_ = p_.given_sigma;
  }
}

std::string PosterSize::addView(const std::vector<Vec2>& corners, const Pose3& T) {
  if (!structure_.addView(corners, T)) return "";
  last_ = structure_.measure();
  if (!last_.valid || !(last_.scale_sigma <= p_.max_sigma)) return "";
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(2);
  const auto measured = [&] {
    std::ostringstream m;
    m.setf(std::ios::fixed);
    m.precision(2);
    m << last_.model.width() << " x " << last_.model.height() << " m (" << std::setprecision(1)
      << 100 * last_.scale_sigma << " %, " << last_.views << " views over " << std::setprecision(2)
      << last_.baseline << " m)";
    return m.str();
  };
  switch (source_) {
    case SizeSource::kUnknown:
      model_ = last_.model;
      sigma_ = last_.scale_sigma;
      source_ = SizeSource::kMeasured;
      os << "poster size measured from the motion: " << measured();
      return os.str();
    case SizeSource::kMeasured:
      model_ = last_.model;
      sigma_ = last_.scale_sigma;
      return "";
    case SizeSource::kGiven:
    case SizeSource::kCorrected: {
      const PosterModel given = PosterModel::rectangle(given_->x(), given_->y());
      const double k = last_.model.height() / given.height();
      mismatches_ = std::abs(k - 1.0) > p_.tolerance ? mismatches_ + 1 : 0;
      agreements_ = std::abs(k - 1.0) < p_.tolerance / 2 ? agreements_ + 1 : 0;
      if (source_ == SizeSource::kGiven) {
        if (mismatches_ < p_.persist) return "";
        source_ = SizeSource::kCorrected;
        os << "poster size given as " << given_->x() << " x " << given_->y() << " m but measured " << measured()
           << ": x" << std::setprecision(2) << k << ", beyond the " << std::setprecision(0) << 100 * p_.tolerance
           << " % tolerance; the measured scale is used";
      } else if (agreements_ >= p_.persist) {
        source_ = SizeSource::kGiven;
        model_ = given;
        sigma_ = p_.given_sigma;
        os << "poster size measured " << measured() << " agrees with the given " << given_->x() << " x "
           << given_->y() << " m again; the given size is used";
        return os.str();
      }
      model_ = given.scaled(k);
      sigma_ = last_.scale_sigma;
      return os.str();
    }
  }
  return "";
}

}  // namespace vs_nav_perception
