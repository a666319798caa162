// fxr_depth — depth unit: plane evaluation at a pixel centre, clamp, UNORM conversion, depth
// test and write (docs/rtl.md; the C++ block is depth_at + depth_test of fxr/depth/depth.hpp).
//
// Z(x, y) = z0 + dzdx*(x - x_ref) + dzdy*(y - y_ref) with P fraction bits below the output LSB,
// sampled at the centre of pixel (px, py), x = px * 2^(S+1) + 2^S (internal units); clamped to
// [zmin, zmax] and to >= 0; stored as round(Z / 2^P) (rnd_conv: half to even, or trn: floor)
// clamped to 2^N - 1; D32F (F32 = 1, N = 32): Z is depth * 2^(ZF + P), stored as the binary32
// bits of the float nearest to Z / 2^(ZF + P) (ties to even), at most 1.0f (the model's
// depth_encode / f32_bits_round). pass = func(new, stored) with the DepthFunc order Never, Less,
// Equal, LEqual, Greater, NotEqual, GEqual, Always (D32F: the unsigned order of non-negative
// floats' bits is their order); the new stored value is the incoming depth when the test passes
// and writes are enabled, else the old one.
//
// Pipeline (latency 6, one pixel per cycle):
//   1  sample offsets dx, dy        2  products dzdx*dx, dzdy*dy     3  sum
//   4  clamp to [zmin, zmax], >= 0  5  UNORM / float rounding        6  compare, write select
module fxr_depth #(
    parameter int S   = 8,   // precision.subpixel_bits
    parameter int N   = 24,  // depth bits: 24 (D24), 16 (D16) or 32 (D32F, with F32 = 1)
    parameter int F32 = 0,   // 1: D32F (float encoding), 0: UNORM
    parameter int ZF  = 32,  // D32F: precision.depth_vertex_frac_bits (ZF + P <= 126: no subnormal)
    parameter int P   = 28,  // plane fraction bits (Budgets::depth_plane_frac), >= 1
    parameter int RNE = 1,   // 1: rnd_conv (ties to even), 0: trn (floor)
    parameter int ZW  = 53,  // width of z0, zmin, zmax (unsigned; N + P + 1)
    parameter int DW  = 76,  // width of dzdx, dzdy (Budgets::depth_coef_bits)
    parameter int XW  = 24,  // width of x_ref, y_ref (Budgets::coord_bits)
    parameter int PW  = 12   // width of the pixel position (unsigned; max_viewport_bits)
) (
    input  logic          clk,
    input  logic          rst_n,
    input  logic          in_valid,
    output logic          in_ready,
    input  logic [ZW-1:0] in_z0,
    input  logic [DW-1:0] in_dzdx,
    input  logic [DW-1:0] in_dzdy,
    input  logic [XW-1:0] in_x_ref,
    input  logic [XW-1:0] in_y_ref,
    input  logic [ZW-1:0] in_zmin,
    input  logic [ZW-1:0] in_zmax,
    input  logic [PW-1:0] in_px,
    input  logic [PW-1:0] in_py,
    input  logic [N-1:0]  in_stored,
    input  logic [2:0]    in_func,
    input  logic          in_write,
    output logic          out_valid,
    input  logic          out_ready,
    output logic [N-1:0]  out_z,
    output logic          out_pass,
    output logic [N-1:0]  out_value
);
  localparam int SXW = PW + S + 2;  // sample coordinate (signed)
  localparam int DXW = ((SXW > XW) ? SXW : XW) + 1;  // sample minus reference vertex
  localparam int TW = DW + DXW;  // a product term
  localparam int SW = ((TW > ZW) ? TW : ZW) + 2;  // the plane value
  localparam logic [N-1:0] ZMAX_OUT = {N{1'b1}};

  logic [6:1] take;
  logic [6:0] valid;
  fxr_pipe_ctrl #(.N(6)) ctrl (
      .clk, .rst_n, .in_valid, .in_ready, .out_valid, .out_ready, .take, .valid
  );

  // Fields that travel down the pipeline unchanged.
  logic [N-1:0] side_stored[5:1];
  logic [2:0] side_func[5:1];
  logic side_write[5:1];
  always_ff @(posedge clk) begin
    if (take[1]) begin
      side_stored[1] <= in_stored;
      side_func[1] <= in_func;
      side_write[1] <= in_write;
    end
    for (int i = 2; i <= 5; i++) begin
      if (take[i]) begin
        side_stored[i] <= side_stored[i-1];
        side_func[i] <= side_func[i-1];
        side_write[i] <= side_write[i-1];
      end
    end
  end

  // ---- stage 1: sample offsets ----
  logic signed [SXW-1:0] xs, ys;
  assign xs = (SXW'(in_px) <<< (S + 1)) + (SXW'(1) <<< S);
  assign ys = (SXW'(in_py) <<< (S + 1)) + (SXW'(1) <<< S);
  logic signed [DXW-1:0] s1_dx, s1_dy;
  logic signed [DW-1:0] s1_dzdx, s1_dzdy;
  logic [ZW-1:0] s1_z0, s1_zmin, s1_zmax;  // unsigned
  always_ff @(posedge clk) begin
    if (take[1]) begin
      s1_dx   <= DXW'(xs) - DXW'($signed(in_x_ref));
      s1_dy   <= DXW'(ys) - DXW'($signed(in_y_ref));
      s1_dzdx <= in_dzdx;
      s1_dzdy <= in_dzdy;
      s1_z0   <= in_z0;
      s1_zmin <= in_zmin;
      s1_zmax <= in_zmax;
    end
  end

  // ---- stage 2: products ----
  logic signed [TW-1:0] s2_tx, s2_ty;
  logic [ZW-1:0] s2_z0, s2_zmin, s2_zmax;
  always_ff @(posedge clk) begin
    if (take[2]) begin
      s2_tx   <= TW'(s1_dzdx) * TW'(s1_dx);
      s2_ty   <= TW'(s1_dzdy) * TW'(s1_dy);
      s2_z0   <= s1_z0;
      s2_zmin <= s1_zmin;
      s2_zmax <= s1_zmax;
    end
  end

  // ---- stage 3: the plane value ----
  logic signed [SW-1:0] s3_z, s3_zmin, s3_zmax;
  always_ff @(posedge clk) begin
    if (take[3]) begin
      s3_z    <= SW'(s2_z0) + SW'(s2_tx) + SW'(s2_ty);  // z0 zero-extended, terms sign-extended
      s3_zmin <= SW'(s2_zmin);
      s3_zmax <= SW'(s2_zmax);
    end
  end

  // ---- stage 4: clamp to the vertices' range, then to >= 0 ----
  logic signed [SW-1:0] zc;
  always_comb begin
    zc = s3_z < s3_zmin ? s3_zmin : (s3_zmax < s3_z ? s3_zmax : s3_z);
    if (zc < 0) zc = '0;
  end
  logic [SW-2:0] s4_z;  // non-negative now
  always_ff @(posedge clk) begin
    if (take[4]) s4_z <= zc[SW-2:0];
  end

  // ---- stage 5: UNORM rounding (round(z / 2^P), clamped to 2^N - 1), or D32F ----
  logic [SW-2:0] zr;
  always_comb begin
    if (RNE != 0)  // add half - 1 plus the kept LSB: carries past a tie only when the kept part is odd
      zr = (s4_z + ((SW-1)'(1) << (P - 1)) - (SW-1)'(1) + (SW-1)'(s4_z[P])) >> P;
    else
      zr = s4_z >> P;
  end
  // D32F: v = s4_z > 0 with len significant bits is v * 2^-(ZF+P); its leading bit has exponent
  // len - 1 - (ZF + P) <= 0 (v <= 2^(ZF+P): the clamp range is [0, 1]), so the result is normal:
  // mantissa m = round(v / 2^(len - 24)) half to even (exact when len <= 24; a carry to 2^24
  // steps the exponent by itself), bits = ((len - 24 - (ZF + P)) + 149) << 23 + m, at most
  // 1.0f = 0x3f800000.
  localparam int FW = SW - 1;
  localparam int LZB = $clog2(FW);  // normalizer steps: shifts of 2^(LZB-1) .. 1 bits
  // The normalizer is a tree: LZB steps, each shifting the value left by 2^k when its top 2^k
  // bits are zero, count the leading zeros; then the top 24 bits are the mantissa, the next bit
  // rounds (half to even, the bits below it sticky).
  function automatic logic [31:0] f32_round(input logic [FW-1:0] v);
    logic [FW-1:0] x;
    logic [LZB:0] lz;
    logic [24:0] m;
    logic round, sticky;
    int len;
    x = v;
    lz = '0;
    for (int k = LZB - 1; k >= 0; k--) begin
      if ((x >> (FW - (1 << k))) == '0) begin
        x = x << (1 << k);
        lz = lz + (LZB + 1)'(1 << k);
      end
    end
    round = x[FW-25];
    sticky = |x[FW-26:0];
    m = {1'b0, x[FW-1 -: 24]} + 25'(round && (sticky || x[FW-24]));
    len = FW - 32'(lz);
    f32_round = 32'((len - 24 - (ZF + P) + 149) << 23) + 32'(m);
    if (v == '0) f32_round = 32'd0;
    else if (f32_round > 32'h3f800000) f32_round = 32'h3f800000;
  endfunction
  logic [N-1:0] s5_z;
  always_ff @(posedge clk) begin
    if (take[5]) begin
      if (F32 != 0) s5_z <= N'(f32_round(s4_z));
      else s5_z <= (zr > (SW-1)'(ZMAX_OUT)) ? ZMAX_OUT : zr[N-1:0];
    end
  end

  // ---- stage 6: depth test and write ----
  logic pass;
  always_comb begin
    unique case (side_func[5])
      3'd0: pass = 1'b0;                     // Never
      3'd1: pass = s5_z < side_stored[5];    // Less
      3'd2: pass = s5_z == side_stored[5];   // Equal
      3'd3: pass = s5_z <= side_stored[5];   // LEqual
      3'd4: pass = s5_z > side_stored[5];    // Greater
      3'd5: pass = s5_z != side_stored[5];   // NotEqual
      3'd6: pass = s5_z >= side_stored[5];   // GEqual
      default: pass = 1'b1;                  // Always
    endcase
  end
  always_ff @(posedge clk) begin
    if (take[6]) begin
      out_z     <= s5_z;
      out_pass  <= pass;
      out_value <= (pass && side_write[5]) ? s5_z : side_stored[5];
    end
  end
  wire unused_ok = &{1'b0, valid};
endmodule
