// fxr_fifo — a FIFO of D entries of W bits between two blocks of fxr_raster_top (docs/rtl.md,
// "The raster pipeline"), valid/ready on both sides.
//
// An entry pushed at the clock edge ending cycle c can be popped from cycle c + 1 (no
// fall-through). A pop frees its slot for a push in the same cycle, so a FIFO of depth 1 passes
// one entry per cycle: in_ready = !full || out_ready. `count` is the occupancy (for the
// harness's high-water marks). This is the credit loop of the timing model's FIFOs
// (docs/timing.md, "Simulation") with a latency of one cycle.
module fxr_fifo #(
    parameter int W = 8,  // entry width
    parameter int D = 2   // depth, >= 1
) (
    input  logic                   clk,
    input  logic                   rst_n,
    input  logic                   in_valid,
    output logic                   in_ready,
    input  logic [W-1:0]           in_data,
    output logic                   out_valid,
    input  logic                   out_ready,
    output logic [W-1:0]           out_data,
    output logic [$clog2(D+1)-1:0] count
);
  localparam int AW = (D > 1) ? $clog2(D) : 1;
  localparam int CW = $clog2(D + 1);
  logic [W-1:0] mem[D];
  logic [AW-1:0] rd, wr;
  logic push, pop;

  assign out_valid = count != '0;
  assign in_ready = (count != CW'(D)) || out_ready;
  assign push = in_valid && in_ready;
  assign pop = out_valid && out_ready;
  assign out_data = mem[rd];

  function automatic logic [AW-1:0] next(input logic [AW-1:0] p);
    next = (p == AW'(D - 1)) ? '0 : p + 1'b1;
  endfunction

  always_ff @(posedge clk or negedge rst_n) begin
    if (!rst_n) begin
      rd <= '0;
      wr <= '0;
      count <= '0;
    end else begin
      if (push) wr <= next(wr);
      if (pop) rd <= next(rd);
      count <= count + CW'(push) - CW'(pop);
    end
  end
  always_ff @(posedge clk) begin
    if (push) mem[wr] <= in_data;
  end
endmodule
