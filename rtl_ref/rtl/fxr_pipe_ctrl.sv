// fxr_pipe_ctrl — valid/ready control of an N-stage pipeline (docs/rtl.md, "Handshake").
//
// Stage i (1..N) holds one transaction when valid[i] is set; stage N drives the unit's output.
// A stage loads its predecessor's content when it is empty or its own content leaves in the
// same cycle, so bubbles collapse under back-pressure and the pipeline accepts one transaction
// per cycle whenever out_ready is high. in_ready depends combinationally on out_ready through
// the chain of full stages (no skid buffers: this is a reference model, not a timing-closed
// design).
module fxr_pipe_ctrl #(
    parameter int N = 1
) (
    input  logic         clk,
    input  logic         rst_n,
    input  logic         in_valid,
    output logic         in_ready,
    output logic         out_valid,
    input  logic         out_ready,
    // take[i]: stage i's data register takes stage i-1's transaction at the next clock edge.
    output logic [N:1]   take,
    output logic [N:0]   valid     // valid[0] = in_valid
);
  logic [N:1] load;
  logic [N:1] full;

  always_comb begin
    logic l;
    l = out_ready;
    for (int i = N; i >= 1; i--) begin
      l = !full[i] || l;
      load[i] = l;
    end
  end

  always_comb begin
    valid[0] = in_valid;
    for (int i = 1; i <= N; i++) valid[i] = full[i];
    for (int i = 1; i <= N; i++) take[i] = load[i] && valid[i-1];
  end

  always_ff @(posedge clk or negedge rst_n) begin
    if (!rst_n) begin
      full <= '0;
    end else begin
      for (int i = 1; i <= N; i++)
        if (load[i]) full[i] <= valid[i-1];
    end
  end

  assign in_ready  = load[1];
  assign out_valid = full[N];
endmodule
