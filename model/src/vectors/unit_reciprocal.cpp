// The `reciprocal` vector unit: m (u1.M) -> r (u1.R) ~ 1/m through fxr::Reciprocal
// (model/src/interp) with the precision block's M, T, k and R.
#include "fxr/interp/reciprocal.hpp"

#include <algorithm>

#include "gen.hpp"

namespace fxr::vectors {

using namespace detail;

RecipConfig recip_config(const PrecisionConfig& p) {
  RecipConfig c;
  c.input_bits = p.recip_input_bits;
  c.table_bits = p.recip_table_bits;
  c.iterations = p.recip_iterations;
  c.output_bits = p.recip_output_bits;
  return c;
}

std::uint64_t reciprocal_model(const Reciprocal& unit, std::uint64_t m) {
  const int M = unit.config().input_bits;
  if (m < (std::uint64_t(1) << M) || m >= (std::uint64_t(2) << M))
    throw std::invalid_argument("reciprocal: m = " + std::to_string(m) + " outside [2^" +
                                std::to_string(M) + ", 2^" + std::to_string(M + 1) + ")");
  return unit(m);
}

namespace detail {
namespace {

class ReciprocalUnit final : public Unit {
 public:
  explicit ReciprocalUnit(const PrecisionConfig& p)
      : Unit(p, make_layout(p)), recip_(recip_config(p)) {}

  static Layout make_layout(const PrecisionConfig& p) {
    return Layout("reciprocal", {{"m", p.recip_input_bits + 1, false, Dir::In},
                                 {"r", p.recip_output_bits + 1, false, Dir::Out}});
  }

  nlohmann::ordered_json parameters() const override {
    return {{"input_bits", precision_.recip_input_bits},
            {"table_bits", precision_.recip_table_bits},
            {"iterations", precision_.recip_iterations},
            {"output_bits", precision_.recip_output_bits},
            {"working_bits", recip_.working_bits()}};
  }

  void evaluate(Values& v) const override {
    v.at(1) = Value(reciprocal_model(recip_, std::uint64_t(v.at(0))));
  }

  Values make(std::uint64_t m) const {
    Values v{Value(m), 0};
    evaluate(v);
    return v;
  }

  std::vector<Values> directed() const override {
    const int M = precision_.recip_input_bits, T = precision_.recip_table_bits;
    const std::uint64_t one = std::uint64_t(1) << M, end = std::uint64_t(2) << M;
    std::vector<std::uint64_t> ms{one, end - 1, one + 1, end - 2, one + (one >> 1)};
    for (int j = 0; j < M; ++j) {  // one bit above 1.0, and 2.0 less one bit
      ms.push_back(one + (std::uint64_t(1) << j));
      ms.push_back(end - (std::uint64_t(1) << j));
    }
    // Both sides of every seed-table interval boundary (at most 256 boundaries: evenly spaced
    // ones for larger tables), and each interval's midpoint.
    const std::uint64_t step = std::uint64_t(1) << (M - T);
    const std::uint64_t entries = std::uint64_t(1) << T;
    const std::uint64_t stride = std::max<std::uint64_t>(1, entries / 256);
    for (std::uint64_t i = 1; i < entries; i += stride) {
      ms.push_back(one + i * step - 1);
      ms.push_back(one + i * step);
      ms.push_back(one + i * step + step / 2);
    }
    std::vector<Values> out;
    for (const std::uint64_t m : ms)
      if (m >= one && m < end) out.push_back(make(m));
    return out;
  }

 protected:
  Values random_one(std::uint64_t& s) const override {
    const int M = precision_.recip_input_bits;
    return make(std::uint64_t(uniform(s, std::int64_t(1) << M, (std::int64_t(2) << M) - 1)));
  }

 private:
  Reciprocal recip_;
};

}  // namespace

std::unique_ptr<Unit> make_reciprocal_unit(const PrecisionConfig& p) {
  return std::make_unique<ReciprocalUnit>(p);
}

}  // namespace detail
}  // namespace fxr::vectors
