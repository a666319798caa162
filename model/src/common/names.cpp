// Names of the configuration enums, as they appear in scene JSON and on the command line.
#include <array>
#include <string>
#include <utility>

#include "fxr/common/name_table.hpp"
#include "fxr/common/precision.hpp"

namespace fxr {
namespace {

using names::join;
using names::lookup;
using names::Table;

constexpr Table<TieRule, 5> kTie{{{TieRule::TopLeft, "top_left"},
                                  {TieRule::TopLeftYUp, "top_left_yup"},
                                  {TieRule::BottomRight, "bottom_right"},
                                  {TieRule::AllInclusive, "all_inclusive"},
                                  {TieRule::AllExclusive, "all_exclusive"}}};
constexpr Table<CullMode, 3> kCull{
    {{CullMode::None, "none"}, {CullMode::Back, "back"}, {CullMode::Front, "front"}}};
constexpr Table<DepthFormat, 3> kDepthFormat{
    {{DepthFormat::D16, "d16"}, {DepthFormat::D24, "d24"}, {DepthFormat::D32F, "d32f"}}};
constexpr Table<DepthFunc, 8> kDepthFunc{{{DepthFunc::Never, "never"},
                                          {DepthFunc::Less, "less"},
                                          {DepthFunc::Equal, "equal"},
                                          {DepthFunc::LEqual, "lequal"},
                                          {DepthFunc::Greater, "greater"},
                                          {DepthFunc::NotEqual, "notequal"},
                                          {DepthFunc::GEqual, "gequal"},
                                          {DepthFunc::Always, "always"}}};
constexpr Table<InterpMode, 2> kInterp{
    {{InterpMode::Perspective, "perspective"}, {InterpMode::Affine, "affine"}}};
constexpr Table<ViewportConvention, 2> kViewport{
    {{ViewportConvention::GL, "gl"}, {ViewportConvention::SeedMinus1, "seed_w_minus_1"}}};
constexpr Table<ClipDepth, 2> kClipDepth{
    {{ClipDepth::NegOneToOne, "neg_one_to_one"}, {ClipDepth::ZeroToOne, "zero_to_one"}}};
constexpr Table<DepthBiasR, 4> kBiasR{{{DepthBiasR::Exact, "exact"},
                                       {DepthBiasR::Double, "double"},
                                       {DepthBiasR::Vendor, "vendor"},
                                       {DepthBiasR::Lsb, "lsb"}}};
constexpr Table<DepthBiasSlope, 2> kBiasSlope{
    {{DepthBiasSlope::Max, "max"}, {DepthBiasSlope::Sqrt, "sqrt"}}};
constexpr Table<VertexArithmetic, 2> kVertexArithmetic{
    {{VertexArithmetic::FP32, "fp32"}, {VertexArithmetic::FP64, "fp64"}}};

}  // namespace

const char* name(TieRule e) {
  return lookup(kTie, e);
}
bool parse(const std::string& s, TieRule& out) {
  return lookup(kTie, s, out);
}
template <>
std::string names_of<TieRule>() {
  return join(kTie);
}

const char* name(CullMode e) {
  return lookup(kCull, e);
}
bool parse(const std::string& s, CullMode& out) {
  return lookup(kCull, s, out);
}
template <>
std::string names_of<CullMode>() {
  return join(kCull);
}

const char* name(DepthFormat e) {
  return lookup(kDepthFormat, e);
}
bool parse(const std::string& s, DepthFormat& out) {
  return lookup(kDepthFormat, s, out);
}
template <>
std::string names_of<DepthFormat>() {
  return join(kDepthFormat);
}

const char* name(DepthFunc e) {
  return lookup(kDepthFunc, e);
}
bool parse(const std::string& s, DepthFunc& out) {
  return lookup(kDepthFunc, s, out);
}
template <>
std::string names_of<DepthFunc>() {
  return join(kDepthFunc);
}

const char* name(InterpMode e) {
  return lookup(kInterp, e);
}
bool parse(const std::string& s, InterpMode& out) {
  return lookup(kInterp, s, out);
}
template <>
std::string names_of<InterpMode>() {
  return join(kInterp);
}

const char* name(ViewportConvention e) {
  return lookup(kViewport, e);
}
bool parse(const std::string& s, ViewportConvention& out) {
  return lookup(kViewport, s, out);
}
template <>
std::string names_of<ViewportConvention>() {
  return join(kViewport);
}

const char* name(ClipDepth e) {
  return lookup(kClipDepth, e);
}
bool parse(const std::string& s, ClipDepth& out) {
  return lookup(kClipDepth, s, out);
}
template <>
std::string names_of<ClipDepth>() {
  return join(kClipDepth);
}

const char* name(DepthBiasR e) {
  return lookup(kBiasR, e);
}
bool parse(const std::string& s, DepthBiasR& out) {
  return lookup(kBiasR, s, out);
}
template <>
std::string names_of<DepthBiasR>() {
  return join(kBiasR);
}

const char* name(DepthBiasSlope e) {
  return lookup(kBiasSlope, e);
}
bool parse(const std::string& s, DepthBiasSlope& out) {
  return lookup(kBiasSlope, s, out);
}
template <>
std::string names_of<DepthBiasSlope>() {
  return join(kBiasSlope);
}

const char* name(VertexArithmetic e) {
  return lookup(kVertexArithmetic, e);
}
bool parse(const std::string& s, VertexArithmetic& out) {
  return lookup(kVertexArithmetic, s, out);
}
template <>
std::string names_of<VertexArithmetic>() {
  return join(kVertexArithmetic);
}

}  // namespace fxr
