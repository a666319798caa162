/* verilator lint_off UNUSEDSIGNAL */
/* verilator lint_off SYNCASYNCNET */
// fxr_tb — plain SystemVerilog testbench of the RTL reference units, no C++ model: loads a golden
// vector file with $readmemh, drives every vector through the unit with random input gaps and
// output stalls, and checks each output against the vector's expected fields.
//
//   fxr_tb +unit=coverage|tile|depth|reciprocal +vectors=FILE.hex [+seed=N] [+gap=PCT] [+stall=PCT]
//
// Prints "PASS n vectors" or the first mismatches and "FAIL"; exits non-zero on a failure ($fatal)
// or a malformed invocation. The layouts are the default precision's (fxr_tb_pkg).
module fxr_tb;
  import fxr_tb_pkg::*;
  logic clk = 0;
  logic rst_n = 0;
  initial forever #5 clk = ~clk;

  string unit, path;
  int seed = 1, gap = 25, stall = 25, n = 0;
  logic go = 0;
  logic done_c, done_t, done_d, done_r;
  int err_c, err_t, err_d, err_r;

  initial begin
    if (!$value$plusargs("unit=%s", unit) || !$value$plusargs("vectors=%s", path))
      $fatal(2, "usage: fxr_tb +unit=coverage|tile|depth|reciprocal +vectors=FILE.hex");
    void'($value$plusargs("seed=%d", seed));
    void'($value$plusargs("gap=%d", gap));
    void'($value$plusargs("stall=%d", stall));
    void'($urandom(seed));
    n = count_lines(path);
    if (n <= 0) $fatal(2, "%s: cannot read, or no vectors", path);
    if (n > MAX_VECTORS) $fatal(2, "%s: %0d vectors, at most %0d", path, n, MAX_VECTORS);
    if (unit != "coverage" && unit != "tile" && unit != "depth" && unit != "reciprocal")
      $fatal(2, "unknown unit '%s'", unit);
    repeat (2) @(posedge clk);
    rst_n = 1;
    go = 1;
  end

  tb_coverage u_c (.clk, .rst_n, .go(go && unit == "coverage"), .path, .n, .gap, .stall,
                   .done(done_c), .errors(err_c));
  tb_tile     u_t (.clk, .rst_n, .go(go && unit == "tile"), .path, .n, .gap, .stall,
                   .done(done_t), .errors(err_t));
  tb_depth    u_d (.clk, .rst_n, .go(go && unit == "depth"), .path, .n, .gap, .stall,
                   .done(done_d), .errors(err_d));
  tb_recip    u_r (.clk, .rst_n, .go(go && unit == "reciprocal"), .path, .n, .gap, .stall,
                   .done(done_r), .errors(err_r));

  int cycles = 0;
  always @(posedge clk) begin
    cycles <= cycles + 1;
    if (done_c || done_t || done_d || done_r) begin
      if (err_c + err_t + err_d + err_r != 0) begin
        $display("FAIL %s: %0d of %0d vectors mismatch (%s)", unit, err_c + err_t + err_d + err_r, n, path);
        $fatal(1, "vector mismatch");
      end
      $display("PASS %s: %0d vectors, %0d cycles (%s)", unit, n, cycles, path);
      $finish;
    end
    if (go && cycles > 100 * (n + 100)) $fatal(1, "timeout: the unit stopped handshaking");
  end
endmodule

/* verilator lint_off DECLFILENAME */
// The handshake driver and checker shared by the four benches, written out per unit (the
// vector struct and the DUT differ). sent/recv index the vector memory.
module tb_coverage (
    input  logic  clk, rst_n, go,
    input  string path,
    input  int    n, gap, stall,
    output logic  done,
    output int    errors
);
  import fxr_tb_pkg::*;
  coverage_vec_t mem[MAX_VECTORS];
  int sent = 0, recv = 0;
  logic in_valid = 0, out_ready = 0, in_ready, out_valid;
  logic [3:0] out_mask;
  coverage_vec_t cur, exp_v;
  assign cur = mem[sent];
  assign exp_v = mem[recv];
  initial begin
    errors = 0;
    wait (go);
    $readmemh(path, mem, 0, n - 1);
  end
  fxr_coverage #(.S(8), .CW(25), .EW(48), .PW(12)) dut (
      .clk, .rst_n, .in_valid, .in_ready,
      .in_a({cur.e2.a, cur.e1.a, cur.e0.a}), .in_b({cur.e2.b, cur.e1.b, cur.e0.b}),
      .in_c({cur.e2.c, cur.e1.c, cur.e0.c}), .in_bias({cur.e2.bias, cur.e1.bias, cur.e0.bias}),
      .in_qx(cur.qx), .in_qy(cur.qy), .out_valid, .out_ready, .out_mask);
  always @(posedge clk) begin
    if (go && rst_n) begin
      int s;
      s = sent + int'(in_valid && in_ready);
      sent <= s;
      if (!in_valid || in_ready) in_valid <= s < n && int'($urandom % 100) >= gap;
      out_ready <= int'($urandom % 100) >= stall;
      if (out_valid && out_ready) begin
        if (out_mask !== exp_v.mask) begin
          if (errors < 5)
            $display("mismatch: coverage vector %0d: mask %h, expected %h", recv, out_mask,
                     exp_v.mask);
          errors <= errors + 1;
        end
        recv <= recv + 1;
      end
    end
  end
  assign done = go && recv == n;
endmodule

module tb_tile (
    input  logic  clk, rst_n, go,
    input  string path,
    input  int    n, gap, stall,
    output logic  done,
    output int    errors
);
  import fxr_tb_pkg::*;
  tile_vec_t mem[MAX_VECTORS];
  int sent = 0, recv = 0;
  logic in_valid = 0, out_ready = 0, in_ready, out_valid;
  logic [1:0] out_class;
  tile_vec_t cur, exp_v;
  assign cur = mem[sent];
  assign exp_v = mem[recv];
  initial begin
    errors = 0;
    wait (go);
    $readmemh(path, mem, 0, n - 1);
  end
  fxr_tile #(.S(8), .CW(25), .EW(48), .PW(12), .LW(4)) dut (
      .clk, .rst_n, .in_valid, .in_ready,
      .in_a({cur.e2.a, cur.e1.a, cur.e0.a}), .in_b({cur.e2.b, cur.e1.b, cur.e0.b}),
      .in_c({cur.e2.c, cur.e1.c, cur.e0.c}), .in_bias({cur.e2.bias, cur.e1.bias, cur.e0.bias}),
      .in_tx(cur.tx), .in_ty(cur.ty), .in_log2_size(cur.log2_size), .out_valid, .out_ready,
      .out_class);
  always @(posedge clk) begin
    if (go && rst_n) begin
      int s;
      s = sent + int'(in_valid && in_ready);
      sent <= s;
      if (!in_valid || in_ready) in_valid <= s < n && int'($urandom % 100) >= gap;
      out_ready <= int'($urandom % 100) >= stall;
      if (out_valid && out_ready) begin
        if (out_class !== exp_v.cls) begin
          if (errors < 5)
            $display("mismatch: tile vector %0d: class %0d, expected %0d", recv, out_class,
                     exp_v.cls);
          errors <= errors + 1;
        end
        recv <= recv + 1;
      end
    end
  end
  assign done = go && recv == n;
endmodule

module tb_depth (
    input  logic  clk, rst_n, go,
    input  string path,
    input  int    n, gap, stall,
    output logic  done,
    output int    errors
);
  import fxr_tb_pkg::*;
  depth_vec_t mem[MAX_VECTORS];
  int sent = 0, recv = 0;
  logic in_valid = 0, out_ready = 0, in_ready, out_valid, out_pass;
  logic [23:0] out_z, out_value;
  depth_vec_t cur, exp_v;
  assign cur = mem[sent];
  assign exp_v = mem[recv];
  initial begin
    errors = 0;
    wait (go);
    $readmemh(path, mem, 0, n - 1);
  end
  fxr_depth #(.S(8), .N(24), .P(28), .RNE(1), .ZW(53), .DW(76), .XW(24), .PW(12)) dut (
      .clk, .rst_n, .in_valid, .in_ready, .in_z0(cur.z0), .in_dzdx(cur.dzdx),
      .in_dzdy(cur.dzdy), .in_x_ref(cur.x_ref), .in_y_ref(cur.y_ref), .in_zmin(cur.zmin),
      .in_zmax(cur.zmax), .in_px(cur.px), .in_py(cur.py), .in_stored(cur.stored),
      .in_func(cur.func), .in_write(cur.write), .out_valid, .out_ready, .out_z, .out_pass,
      .out_value);
  always @(posedge clk) begin
    if (go && rst_n) begin
      int s;
      s = sent + int'(in_valid && in_ready);
      sent <= s;
      if (!in_valid || in_ready) in_valid <= s < n && int'($urandom % 100) >= gap;
      out_ready <= int'($urandom % 100) >= stall;
      if (out_valid && out_ready) begin
        if (out_z !== exp_v.z || out_pass !== exp_v.pass || out_value !== exp_v.new_stored) begin
          if (errors < 5)
            $display("mismatch: depth vector %0d: z %0d pass %0d new %0d, expected %0d %0d %0d",
                     recv, out_z, out_pass, out_value, exp_v.z, exp_v.pass, exp_v.new_stored);
          errors <= errors + 1;
        end
        recv <= recv + 1;
      end
    end
  end
  assign done = go && recv == n;
endmodule

module tb_recip (
    input  logic  clk, rst_n, go,
    input  string path,
    input  int    n, gap, stall,
    output logic  done,
    output int    errors
);
  import fxr_tb_pkg::*;
  recip_vec_t mem[MAX_VECTORS];
  int sent = 0, recv = 0;
  logic in_valid = 0, out_ready = 0, in_ready, out_valid;
  logic [24:0] out_r;
  recip_vec_t cur, exp_v;
  assign cur = mem[sent];
  assign exp_v = mem[recv];
  initial begin
    errors = 0;
    wait (go);
    $readmemh(path, mem, 0, n - 1);
  end
  fxr_recip #(.M(24), .T(8), .K(1), .R(24)) dut (
      .clk, .rst_n, .in_valid, .in_ready, .in_m(cur.m), .out_valid, .out_ready, .out_r);
  always @(posedge clk) begin
    if (go && rst_n) begin
      int s;
      s = sent + int'(in_valid && in_ready);
      sent <= s;
      if (!in_valid || in_ready) in_valid <= s < n && int'($urandom % 100) >= gap;
      out_ready <= int'($urandom % 100) >= stall;
      if (out_valid && out_ready) begin
        if (out_r !== exp_v.r) begin
          if (errors < 5)
            $display("mismatch: reciprocal vector %0d: r %0d, expected %0d", recv, out_r,
                     exp_v.r);
          errors <= errors + 1;
        end
        recv <= recv + 1;
      end
    end
  end
  assign done = go && recv == n;
endmodule
