// Names of the texture unit's enums, as they appear in scene JSON (fxr/texture/texture.hpp).
#include <array>
#include <string>
#include <utility>

#include "fxr/common/name_table.hpp"
#include "fxr/texture/texture.hpp"

namespace fxr {
namespace {

using names::join;
using names::lookup;
using names::Table;

constexpr Table<Wrap, 3> kWrap{{{Wrap::Repeat, "repeat"},
                                {Wrap::ClampToEdge, "clamp_to_edge"},
                                {Wrap::MirroredRepeat, "mirrored_repeat"}}};
constexpr Table<Filter, 2> kFilter{{{Filter::Nearest, "nearest"}, {Filter::Linear, "linear"}}};
constexpr Table<MipFilter, 3> kMip{
    {{MipFilter::None, "none"}, {MipFilter::Nearest, "nearest"}, {MipFilter::Linear, "linear"}}};
constexpr Table<CubeFace, 6> kFace{{{CubeFace::PosX, "+x"},
                                    {CubeFace::NegX, "-x"},
                                    {CubeFace::PosY, "+y"},
                                    {CubeFace::NegY, "-y"},
                                    {CubeFace::PosZ, "+z"},
                                    {CubeFace::NegZ, "-z"}}};

}  // namespace

const char* name(Wrap e) {
  return lookup(kWrap, e);
}
const char* name(Filter e) {
  return lookup(kFilter, e);
}
const char* name(MipFilter e) {
  return lookup(kMip, e);
}
const char* name(CubeFace e) {
  return lookup(kFace, e);
}
bool parse(const std::string& s, Wrap& out) {
  return lookup(kWrap, s, out);
}
bool parse(const std::string& s, Filter& out) {
  return lookup(kFilter, s, out);
}
bool parse(const std::string& s, MipFilter& out) {
  return lookup(kMip, s, out);
}
std::string wrap_names() {
  return join(kWrap);
}
std::string filter_names() {
  return join(kFilter);
}
std::string mip_filter_names() {
  return join(kMip);
}

}  // namespace fxr
