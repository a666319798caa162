// fxr_tile — tile classifier: the tile walk's trivial reject / trivial accept for one tile
// (docs/rtl.md; the C++ block is fxr::tile_class of fxr/raster/raster.hpp, the test of the walk's
// Walker::tile() without the bounding box).
//
// For each of the three edges E'_i(x, y) = a_i*x + b_i*y + c_i - bias_i over internal units of
// 2^-(S+1) pixel, the tile of T = 2^log2_size pixels with first pixel (tx, ty) has its corner
// samples at the origin sample (tx*2^(S+1) + 2^S, ty*2^(S+1) + 2^S) plus 0 or
// ext = (T - 1)*2^(S+1) in x and y. E' is linear, so its largest value over the corners is
// E'(origin) + hi_i with hi_i = max(a_i, 0)*ext + max(b_i, 0)*ext and its smallest
// E'(origin) + lo_i with lo_i = min(a_i, 0)*ext + min(b_i, 0)*ext (ext*a is a shift difference:
// (a << (log2_size + S + 1)) - (a << (S + 1))). Reject when some edge's largest value is
// negative, accept when no edge's smallest value is, else partial:
// class 0 reject, 1 partial, 2 accept (the tile vector file's `class` field).
//
// Pipeline (latency 3, one tile per cycle):
//   1  origin sample coordinates, the products a_i*x, b_i*y, the corner offsets hi_i, lo_i
//   2  E'_i at the origin, plus hi_i and lo_i: each edge's largest and smallest corner value
//   3  sign tests: OR over the edges -> class
// The internal width IW holds every product and sum exactly for any port values (any log2_size
// of its LW bits), so the RTL computes the exact integer test.
module fxr_tile #(
    parameter int S  = 8,   // precision.subpixel_bits
    parameter int CW = 25,  // width of a, b (Budgets::edge_coef_bits)
    parameter int EW = 48,  // width of c (Budgets::edge_value_bits)
    parameter int PW = 12,  // width of the tile position (unsigned pixels; max_viewport_bits)
    parameter int LW = 4    // width of log2_size (the tile size T = 2^log2_size pixels)
) (
    input  logic                 clk,
    input  logic                 rst_n,
    input  logic                 in_valid,
    output logic                 in_ready,
    input  logic [3*CW-1:0]      in_a,  // edge i in bits [i*CW +: CW]
    input  logic [3*CW-1:0]      in_b,
    input  logic [3*EW-1:0]      in_c,  // edge i in bits [i*EW +: EW]
    input  logic [2:0]           in_bias,
    input  logic [PW-1:0]        in_tx,
    input  logic [PW-1:0]        in_ty,
    input  logic [LW-1:0]        in_log2_size,
    output logic                 out_valid,
    input  logic                 out_ready,
    output logic [1:0]           out_class
);
  localparam int TW = (1 << LW) - 1;  // the largest log2_size
  localparam int MW = (PW > TW) ? PW : TW;
  localparam int XW = MW + S + 3;  // a sample coordinate or offset (signed), the far corner included
  localparam int PRW = CW + XW;  // a*x, a*ext
  localparam int IW = ((PRW > EW) ? PRW : EW) + 3;  // E' at any corner

  logic [3:1] take;
  logic [3:0] valid;
  fxr_pipe_ctrl #(.N(3)) ctrl (
      .clk, .rst_n, .in_valid, .in_ready, .out_valid, .out_ready, .take, .valid
  );

  // ---- stage 1: products and corner offsets ----
  logic signed [XW-1:0] xs, ys;
  assign xs = (XW'(in_tx) <<< (S + 1)) + (XW'(1) <<< S);
  assign ys = (XW'(in_ty) <<< (S + 1)) + (XW'(1) <<< S);

  // v * ext = v * (2^log2_size - 1) * 2^(S+1), as a difference of shifts.
  function automatic logic signed [IW-1:0] times_ext(input logic signed [IW-1:0] v,
                                                     input logic [LW-1:0] l);
    times_ext = (v <<< (32'(l) + S + 1)) - (v <<< (S + 1));
  endfunction

  logic signed [IW-1:0] s1_ta[3], s1_tb[3], s1_c[3], s1_hi[3], s1_lo[3];
  always_ff @(posedge clk) begin
    if (take[1]) begin
      for (int i = 0; i < 3; i++) begin
        logic signed [IW-1:0] a, b, ea, eb;
        a = IW'($signed(in_a[i*CW +: CW]));
        b = IW'($signed(in_b[i*CW +: CW]));
        ea = times_ext(a, in_log2_size);
        eb = times_ext(b, in_log2_size);
        s1_ta[i] <= a * IW'(xs);
        s1_tb[i] <= b * IW'(ys);
        s1_c[i]  <= IW'($signed(in_c[i*EW +: EW])) - IW'(in_bias[i]);
        s1_hi[i] <= (a > 0 ? ea : '0) + (b > 0 ? eb : '0);
        s1_lo[i] <= (a < 0 ? ea : '0) + (b < 0 ? eb : '0);
      end
    end
  end

  // ---- stage 2: each edge's largest and smallest value over the corner samples ----
  logic signed [IW-1:0] s2_max[3], s2_min[3];
  always_ff @(posedge clk) begin
    if (take[2]) begin
      for (int i = 0; i < 3; i++) begin
        s2_max[i] <= s1_ta[i] + s1_tb[i] + s1_c[i] + s1_hi[i];
        s2_min[i] <= s1_ta[i] + s1_tb[i] + s1_c[i] + s1_lo[i];
      end
    end
  end

  // ---- stage 3: the sign tests ----
  logic some_out, all_in;
  always_comb begin
    some_out = 1'b0;
    all_in = 1'b1;
    for (int i = 0; i < 3; i++) begin
      some_out = some_out || s2_max[i][IW-1];
      all_in = all_in && !s2_min[i][IW-1];
    end
  end
  always_ff @(posedge clk) begin
    if (take[3]) out_class <= some_out ? 2'd0 : all_in ? 2'd2 : 2'd1;
  end
  wire unused_ok = &{1'b0, valid};
endmodule
