// fxr_coverage — 2x2 quad coverage evaluator (docs/rtl.md; the C++ block is the quad test of
// fxr/raster/raster.hpp with the edges of fxr/setup/setup.hpp).
//
// For each of the three edges E_i(x, y) = a_i*x + b_i*y + c_i over internal units of
// 2^-(S+1) pixel, a sample is inside when E_i >= bias_i (bias 1 on an exclusive edge: the tie
// rule). The quad's pixels (qx, qy), (qx+1, qy), (qx, qy+1), (qx+1, qy+1) are sampled at their
// centres, sample_coord(p) = p * 2^(S+1) + 2^S, and are mask bits 0, 1, 2, 3.
//
// Pipeline (latency 3, one quad per cycle):
//   1  sample coordinates and the products a_i*x, b_i*y
//   2  E_i at the four pixel centres (the steps a_i*2^(S+1), b_i*2^(S+1) are shifts)
//   3  compare with the bias, AND over the edges -> mask
// The internal width IW holds every product and sum exactly, so the RTL equals the exact
// integer E (the model's 64-bit E equals it wherever the edge budget holds).
module fxr_coverage #(
    parameter int S  = 8,   // precision.subpixel_bits
    parameter int CW = 25,  // width of a, b (Budgets::edge_coef_bits)
    parameter int EW = 48,  // width of c (Budgets::edge_value_bits)
    parameter int PW = 12   // width of the quad position (unsigned pixels; max_viewport_bits)
) (
    input  logic                 clk,
    input  logic                 rst_n,
    input  logic                 in_valid,
    output logic                 in_ready,
    input  logic [3*CW-1:0]      in_a,  // edge i in bits [i*CW +: CW]
    input  logic [3*CW-1:0]      in_b,
    input  logic [3*EW-1:0]      in_c,  // edge i in bits [i*EW +: EW]
    input  logic [2:0]           in_bias,
    input  logic [PW-1:0]        in_qx,
    input  logic [PW-1:0]        in_qy,
    output logic                 out_valid,
    input  logic                 out_ready,
    output logic [3:0]           out_mask
);
  localparam int XW = PW + S + 3;  // sample coordinate (signed), the quad's second pixel included
  localparam int PRW = CW + XW;  // a*x
  localparam int IW = ((PRW > EW) ? PRW : EW) + 3;  // E at any of the four pixels

  logic [3:1] take;
  logic [3:0] valid;
  fxr_pipe_ctrl #(.N(3)) ctrl (
      .clk, .rst_n, .in_valid, .in_ready, .out_valid, .out_ready, .take, .valid
  );

  // ---- stage 1: products ----
  logic signed [XW-1:0] xs, ys;
  assign xs = (XW'(in_qx) <<< (S + 1)) + (XW'(1) <<< S);
  assign ys = (XW'(in_qy) <<< (S + 1)) + (XW'(1) <<< S);

  logic signed [IW-1:0] s1_ta[3], s1_tb[3], s1_c[3], s1_sx[3], s1_sy[3];
  logic [2:0] s1_bias;
  always_ff @(posedge clk) begin
    if (take[1]) begin
      for (int i = 0; i < 3; i++) begin
        s1_ta[i] <= IW'($signed(in_a[i*CW +: CW])) * IW'(xs);
        s1_tb[i] <= IW'($signed(in_b[i*CW +: CW])) * IW'(ys);
        s1_c[i]  <= IW'($signed(in_c[i*EW +: EW]));
        s1_sx[i] <= IW'($signed(in_a[i*CW +: CW])) <<< (S + 1);
        s1_sy[i] <= IW'($signed(in_b[i*CW +: CW])) <<< (S + 1);
      end
      s1_bias <= in_bias;
    end
  end

  // ---- stage 2: edge values at the four pixel centres ----
  logic signed [IW-1:0] s2_e[3][4];
  logic [2:0] s2_bias;
  always_ff @(posedge clk) begin
    if (take[2]) begin
      for (int i = 0; i < 3; i++) begin
        s2_e[i][0] <= s1_ta[i] + s1_tb[i] + s1_c[i];
        s2_e[i][1] <= s1_ta[i] + s1_tb[i] + s1_c[i] + s1_sx[i];
        s2_e[i][2] <= s1_ta[i] + s1_tb[i] + s1_c[i] + s1_sy[i];
        s2_e[i][3] <= s1_ta[i] + s1_tb[i] + s1_c[i] + s1_sx[i] + s1_sy[i];
      end
      s2_bias <= s1_bias;
    end
  end

  // ---- stage 3: the tie-biased test ----
  logic [3:0] mask;
  always_comb begin
    for (int p = 0; p < 4; p++) begin
      mask[p] = 1'b1;
      for (int i = 0; i < 3; i++)
        mask[p] = mask[p] && ($signed(s2_e[i][p]) >= $signed(IW'(s2_bias[i])));
    end
  end
  always_ff @(posedge clk) begin
    if (take[3]) out_mask <= mask;
  end
  wire unused_ok = &{1'b0, valid};
endmodule
