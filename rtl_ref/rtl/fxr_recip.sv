// fxr_recip — reciprocal unit (docs/rtl.md; the C++ block is fxr::Reciprocal of
// fxr/interp/reciprocal.hpp, docs/interp.md "Reciprocal unit").
//
// m = 1.f with M fraction bits, as an integer in [2^M, 2^(M+1)). The seed table entry
// round(2^(T+1) / (2^(T+1) + 2i + 1)) (W fraction bits, ties to even) is indexed by the top T
// fraction bits; K Newton-Raphson steps r' = r * (2 - m*r) follow, each product rounded half to
// even to W = R + 2 fraction bits; the result is rounded half to even to R fraction bits and
// clamped to [2^(R-1), 2^R].
//
// Pipeline (latency 2K + 2, one input per cycle):
//   1          table look-up
//   2k, 2k+1   step k: p = m*r rounded to W bits; r = r*(2 - p) rounded to W bits
//   2K + 2     final rounding to R bits and clamp
// The table is a ROM filled at time 0 by the constant function below (the same formula as
// the model's, written separately).
module fxr_recip #(
    parameter int M = 24,  // precision.recip_input_bits
    parameter int T = 8,   // precision.recip_table_bits (T <= M, T <= 16)
    parameter int K = 1,   // precision.recip_iterations
    parameter int R = 24   // precision.recip_output_bits
) (
    input  logic         clk,
    input  logic         rst_n,
    input  logic         in_valid,
    output logic         in_ready,
    input  logic [M:0]   in_m,
    output logic         out_valid,
    input  logic         out_ready,
    output logic [R:0]   out_r
);
  localparam int W = R + 2;        // working fraction bits
  localparam int RW = W + 3;       // iterate r (signed; values in (0, 2) hold with room)
  localparam int PRW = (M + 1 > RW ? M + 1 : RW) + RW;  // m * r and r * (2 - p)
  localparam int NS = 2 * K + 2;   // pipeline stages

  // ---- seed table ----
  function automatic logic [W:0] seed_entry(int i);
    logic [63:0] num, den, q, rem;
    num = 64'(1) << (T + 1 + W);
    den = (64'(1) << (T + 1)) + 64'(2 * i + 1);
    q = num / den;
    rem = num % den;
    if (2 * rem > den || (2 * rem == den && q[0])) q = q + 1;
    seed_entry = q[W:0];
  endfunction
  logic [W:0] rom[2**T];  // a ROM: filled once, by a constant function
  initial begin
    for (int i = 0; i < 2 ** T; i++) rom[i] = seed_entry(i);
  end

  logic [NS:1] take;
  logic [NS:0] valid;
  fxr_pipe_ctrl #(.N(NS)) ctrl (
      .clk, .rst_n, .in_valid, .in_ready, .out_valid, .out_ready, .take, .valid
  );

  // Stage registers: m and the iterate r (or the product p in the first half of a step).
  logic [M:0] st_m[NS-1:1];
  logic signed [RW-1:0] st_r[NS-1:1];
  logic signed [RW-1:0] st_p[NS-1:1];

  // ---- stage 1: look-up ----
  always_ff @(posedge clk) begin
    if (take[1]) begin
      st_m[1] <= in_m;
      st_r[1] <= RW'(rom[in_m[M-1-:T]]);
      st_p[1] <= '0;
    end
  end

  // Round-half-even of v / 2^s for s >= 1 (two's complement v: floor plus the rounding bit).
  function automatic logic signed [PRW-1:0] rne_shift(logic signed [PRW-1:0] v, int s);
    logic signed [PRW-1:0] fl, rem, half;
    fl = v >>> s;
    rem = v - (fl <<< s);
    half = PRW'(1) <<< (s - 1);
    if (rem > half || (rem == half && fl[0])) fl = fl + 1;
    rne_shift = fl;
  endfunction

  // ---- stages 2..2K+1: Newton-Raphson ----
  localparam logic signed [RW-1:0] TWO = RW'(2) <<< W;
  for (genvar k = 0; k < K; k++) begin : g_step
    localparam int A = 2 * k + 2;  // p = m * r
    localparam int B = 2 * k + 3;  // r = r * (2 - p)
    logic signed [RW-1:0] two_minus_p;
    assign two_minus_p = TWO - st_p[A];
    always_ff @(posedge clk) begin
      if (take[A]) begin
        st_m[A] <= st_m[A-1];
        st_r[A] <= st_r[A-1];
        st_p[A] <= RW'(rne_shift(PRW'($signed({1'b0, st_m[A-1]})) * PRW'(st_r[A-1]), M));
      end
      if (take[B]) begin
        st_m[B] <= st_m[A];
        st_r[B] <= RW'(rne_shift(PRW'(st_r[A]) * PRW'(two_minus_p), W));
        st_p[B] <= '0;
      end
    end
  end

  // ---- stage 2K+2: output rounding and clamp ----
  localparam logic signed [PRW-1:0] LO = PRW'(1) <<< (R - 1);
  localparam logic signed [PRW-1:0] HI = PRW'(1) <<< R;
  logic signed [PRW-1:0] fin;
  assign fin = rne_shift(PRW'(st_r[NS-1]), W - R);
  always_ff @(posedge clk) begin
    if (take[NS]) out_r <= (fin < LO) ? LO[R:0] : ((fin > HI) ? HI[R:0] : fin[R:0]);
  end
  wire unused_ok = &{1'b0, valid, st_m[NS-1], st_p[NS-1]};
endmodule
