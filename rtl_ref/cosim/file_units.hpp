// file_units.hpp — transactions to and from the vector files of vectors/README.md: the field
// layouts of the coverage, tile, depth and reciprocal units (as the README's tables give them), and
// the conversion of a file's rows into input transactions and expected outputs.
#pragma once

#include <string>
#include <vector>

#include "units.hpp"
#include "vector_file.hpp"

namespace fxr::rtl {

// Field layouts for a precision configuration (widths from derive_budgets).
std::vector<VField> coverage_layout(const PrecisionConfig& p);
std::vector<VField> tile_layout(const PrecisionConfig& p);
std::vector<VField> depth_layout(const PrecisionConfig& p);
std::vector<VField> recip_layout(const RecipConfig& c);

// Rows of a vector file: inputs and the given outputs.
std::vector<std::vector<fxp::i128>> coverage_rows(const std::vector<CoverageIn>& in,
                                                  const std::vector<CoverageOut>& out);
std::vector<std::vector<fxp::i128>> tile_rows(const std::vector<TileIn>& in,
                                              const std::vector<TileOut>& out);
std::vector<std::vector<fxp::i128>> depth_rows(const std::vector<DepthIn>& in,
                                               const std::vector<DepthOut>& out);
std::vector<std::vector<fxp::i128>> recip_rows(const std::vector<RecipIn>& in,
                                               const std::vector<RecipOut>& out);

// A file's transactions and expected outputs (fields looked up by name; VectorError on a
// missing field or a value out of range).
void coverage_from(const Vectors& v, std::vector<CoverageIn>& in, std::vector<CoverageOut>& out);
void tile_from(const Vectors& v, std::vector<TileIn>& in, std::vector<TileOut>& out);
void depth_from(const Vectors& v, int plane_frac, std::vector<DepthIn>& in,
                std::vector<DepthOut>& out);
void recip_from(const Vectors& v, std::vector<RecipIn>& in, std::vector<RecipOut>& out);

}  // namespace fxr::rtl
