// fxr_raster_top — a whole raster pipeline: set-up triangles in, depth, colour and per-pixel
// coverage counts in memories held here (docs/rtl.md, "The raster pipeline"; the C++ model it
// matches is fxr::RasterCore's walk, depth stage and flat-colour ROP, model/src/raster/ and
// model/src/pipeline/).
//
//   in ──► [tri FIFO] ──► walk ──► [tile FIFO] ──► coverage ──► [quad FIFO] ──► depth ──► [ROP FIFO] ──► rop
//          F_TRI          fxr_tile  F_TILE          fxr_coverage F_QUAD          4 × fxr_depth F_ROP
//
// in        one set-up record per cycle (valid/ready); a record with in_drop set (setup dropped
//           the triangle) is consumed and discarded.
// walk      the tile sequencer: the hierarchical walk of fxr::rasterize over NL levels of
//           2^TL[4l +: 4] pixels, one tile test per cycle through one fxr_tile (latency 3). A
//           stack of range generators holds the levels still to visit; a partial tile above the
//           last level pushes the generator of its children (clipped to the bounding box as the
//           model's walk does); an accepted tile inside the bounding box and a partial tile of the
//           last level go to the tile FIFO. The next triangle starts when no tile test that can
//           still descend is in flight.
// coverage  every quad position of a tile, one per cycle, through one fxr_coverage (latency 3):
//           an accepted tile's quads are full, a partial one's masks are cut to the bounding box;
//           quads with an empty mask end here.
// depth     a quad per cycle through four fxr_depth lanes (latency 6) against the depth buffer
//           (read when the quad enters, written per live pixel when it leaves); the coverage
//           counts (+1 per covered pixel) are updated when it enters. A quad waits while a quad
//           in flight covers one of its pixels (read-after-write hazard).
// rop       writes the triangle's flat colour into the live pixels.
//
// Every block has small counters (32 bits, wrapping): busy (a transfer into its datapath),
// stalled (its output valid && !ready), starved (nothing to do, its input FIFO empty); the depth
// stage also counts its hazard waits. The memories are quad-addressed (one word = the four
// pixels of a 2x2 quad) over a 2^FBL × 2^FBL framebuffer; the harness fills and reads them
// through the dbg_ port (combinational read, write at the clock edge).
module fxr_raster_top #(
    parameter int S      = 8,          // precision.subpixel_bits
    parameter int CW     = 25,         // edge coefficient a, b width
    parameter int EW     = 48,         // edge constant c width
    parameter int PW     = 12,         // pixel position width (max_viewport_bits)
    parameter int N      = 24,         // stored depth bits (24, 16; 32 with F32)
    parameter int F32    = 0,          // 1: D32F
    parameter int ZF     = 32,         // D32F: precision.depth_vertex_frac_bits
    parameter int P      = 28,         // depth plane fraction bits
    parameter int RNE    = 1,          // depth rounding: 1 rnd_conv, 0 trn
    parameter int ZW     = 53,         // z0, zmin, zmax width
    parameter int DW     = 76,         // dzdx, dzdy width
    parameter int XW     = 24,         // x_ref, y_ref width
    parameter int NL     = 3,          // tile levels, 1 .. 4
    parameter int TL     = 32'h246,    // log2 of each level's tile size, level l in bits [4l +: 4]
    parameter int FBL    = 8,          // log2 of the largest framebuffer side (256)
    parameter int CNTW   = 16,         // coverage count bits per pixel
    parameter int F_TRI  = 4,          // FIFO depths
    parameter int F_TILE = 4,
    parameter int F_QUAD = 8,
    parameter int F_ROP  = 8
) (
    input  logic                clk,
    input  logic                rst_n,
    // ---- set-up triangles ----
    input  logic                in_valid,
    output logic                in_ready,
    input  logic                in_drop,
    input  logic [3*CW-1:0]     in_a,      // edge i in bits [i*CW +: CW], two's complement
    input  logic [3*CW-1:0]     in_b,
    input  logic [3*EW-1:0]     in_c,
    input  logic [2:0]          in_bias,
    input  logic [PW:0]         in_x0,     // bounding box [x0, x1) × [y0, y1), pixels
    input  logic [PW:0]         in_y0,
    input  logic [PW:0]         in_x1,
    input  logic [PW:0]         in_y1,
    input  logic [ZW-1:0]       in_z0,
    input  logic [DW-1:0]       in_dzdx,
    input  logic [DW-1:0]       in_dzdy,
    input  logic [XW-1:0]       in_x_ref,
    input  logic [XW-1:0]       in_y_ref,
    input  logic [ZW-1:0]       in_zmin,
    input  logic [ZW-1:0]       in_zmax,
    input  logic [31:0]         in_color,  // RGBA8, R in bits [7:0]
    input  logic [31:0]         in_id,     // triangle id (reported with each depth write)
    // ---- state ----
    input  logic [2:0]          cfg_func,  // DepthFunc order of fxr_depth
    input  logic                cfg_write,
    // ---- memories ----
    input  logic                dbg_we,
    input  logic [2*FBL-3:0]    dbg_addr,  // quad (qx, qy): {qy[FBL-1:1], qx[FBL-1:1]}
    input  logic [4*N-1:0]      dbg_wdepth,
    input  logic [127:0]        dbg_wcolor,
    output logic [4*N-1:0]      dbg_rdepth,
    output logic [127:0]        dbg_rcolor,
    output logic [4*CNTW-1:0]   dbg_rcount,
    // ---- each depth-stage result (for the harness's mismatch report) ----
    output logic                ev_valid,
    output logic [PW-1:0]       ev_qx,
    output logic [PW-1:0]       ev_qy,
    output logic [3:0]          ev_covered,
    output logic [3:0]          ev_live,
    output logic [31:0]         ev_id,
    // ---- counters ----
    output logic                idle,
    output logic [31:0]         ctr_in_busy,
    output logic [31:0]         ctr_in_stall,
    output logic [31:0]         ctr_walk_busy,
    output logic [31:0]         ctr_walk_stall,
    output logic [31:0]         ctr_walk_starve,
    output logic [31:0]         ctr_cov_busy,
    output logic [31:0]         ctr_cov_stall,
    output logic [31:0]         ctr_cov_starve,
    output logic [31:0]         ctr_dep_busy,
    output logic [31:0]         ctr_dep_stall,
    output logic [31:0]         ctr_dep_starve,
    output logic [31:0]         ctr_dep_hazard,
    output logic [31:0]         ctr_rop_busy,
    output logic [31:0]         ctr_rop_starve,
    output logic [31:0]         fifo_counts  // tri, tile, quad, ROP occupancy, 8 bits each
);
  localparam int GW = PW + 2;  // tile coordinates in a generator (room for one step past x1)
  localparam int QAW = 2 * FBL - 2;
  localparam int QWORDS = 1 << QAW;
  localparam int STACK = 16;

  typedef struct packed {
    logic [PW:0] x0, y0, x1, y1;
  } box_t;
  typedef struct packed {
    logic [3*CW-1:0] a, b;
    logic [3*EW-1:0] c;
    logic [2:0]      bias;
    box_t            box;
  } edges_t;
  typedef struct packed {
    logic [ZW-1:0] z0;
    logic [DW-1:0] dzdx, dzdy;
    logic [XW-1:0] x_ref, y_ref;
    logic [ZW-1:0] zmin, zmax;
    logic [31:0]   color, id;
  } plane_t;
  typedef struct packed {
    edges_t e;
    plane_t p;
  } tri_t;

  function automatic logic [3:0] level_log2(input int l);
    level_log2 = 4'((TL >> (4 * l)) & 15);
  endfunction
  // Whether a tile of level l has children (l < NL - 1).
  function automatic logic has_children(input logic [1:0] l);
    has_children = 32'(l) + 1 < NL;
  endfunction

  // ======================= in: set-up records into the tri FIFO =======================
  tri_t in_tri, tri_head;
  // (Concatenations in the structs' field order, not assignment patterns: Yosys reads these.)
  assign in_tri = {in_a, in_b, in_c, in_bias, in_x0, in_y0, in_x1, in_y1,  // e (box: x0 y0 x1 y1)
                   in_z0, in_dzdx, in_dzdy, in_x_ref, in_y_ref, in_zmin, in_zmax, in_color,
                   in_id};                                                 // p
  logic trif_in_ready, trif_valid, trif_pop;
  logic [$clog2(F_TRI+1)-1:0] trif_count;
  assign in_ready = in_drop || trif_in_ready;
  fxr_fifo #(.W($bits(in_tri)), .D(F_TRI)) tri_fifo (
      .clk, .rst_n, .in_valid(in_valid && !in_drop), .in_ready(trif_in_ready), .in_data(in_tri),
      .out_valid(trif_valid), .out_ready(trif_pop), .out_data(tri_head), .count(trif_count));

  // ======================= walk: the tile sequencer =======================
  typedef struct packed {
    logic [1:0]    level;
    logic [GW-1:0] x0, x1, y0, y1, cx, cy;  // tiles cx, cy; cx in [x0, x1), cy in [y0, y1)
  } gen_t;
  typedef struct packed {
    tri_t          t;
    logic [1:0]    level;
    logic [PW-1:0] tx, ty;
  } wtile_t;
  typedef struct packed {
    tri_t          t;
    logic [PW-1:0] tx, ty;
    logic [3:0]    log2_size;
    logic          accepted;  // accepted inside the bounding box: every quad full
    logic          in_box;    // inside the bounding box (no per-pixel box test)
  } tile_t;

  gen_t stack[STACK];
  logic [4:0] sp;
  tri_t cur;
  logic [4:0] descend_inflight;  // tile tests in flight above the last level

  logic have_gen, head_empty, can_load, loading, issue, gen_done, walk_empty_tri;
  gen_t g, g_next;
  tri_t g_tri;
  logic [GW-1:0] step;
  logic tile_in_ready, tile_out_valid, tile_out_ready;
  logic [1:0] tile_class;
  logic wside_in_ready, wside_valid;
  wtile_t wside_in, wside_head;
  logic [$clog2(4+1)-1:0] wside_count;
  logic [4:0] room;

  assign have_gen = sp != 0;
  assign head_empty = tri_head.e.box.x1 <= tri_head.e.box.x0 || tri_head.e.box.y1 <= tri_head.e.box.y0;
  assign can_load = !have_gen && descend_inflight == 0 && trif_valid;
  assign walk_empty_tri = can_load && head_empty;
  // The generator of the head triangle's top-level tiles. (This and the children's generator
  // below are blocks, not functions of the struct type: Yosys 0.23 reads no such functions.)
  gen_t top_g;
  logic [GW-1:0] top_m;
  assign top_m = ~((GW'(1) << level_log2(0)) - 1'b1);
  always_comb begin
    top_g.level = 2'd0;
    top_g.x0 = GW'(tri_head.e.box.x0) & top_m;
    top_g.y0 = GW'(tri_head.e.box.y0) & top_m;
    top_g.x1 = GW'(tri_head.e.box.x1);
    top_g.y1 = GW'(tri_head.e.box.y1);
    top_g.cx = top_g.x0;
    top_g.cy = top_g.y0;
  end
  assign g = have_gen ? stack[sp[3:0]-1'b1] : top_g;
  assign g_tri = have_gen ? cur : tri_head;
  assign room = 5'(STACK - 1) - sp - 5'(wside_count);
  assign issue = (have_gen || (can_load && !head_empty)) && tile_in_ready && wside_in_ready &&
                 room[4] == 1'b0 && room != 0;
  assign loading = issue && !have_gen;
  assign trif_pop = loading || walk_empty_tri;
  assign step = GW'(1) << level_log2(32'(g.level));
  always_comb begin
    g_next = g;
    gen_done = 1'b0;
    if (g.cx + step < g.x1) begin
      g_next.cx = g.cx + step;
    end else begin
      g_next.cx = g.x0;
      g_next.cy = g.cy + step;
      gen_done = g.cy + step >= g.y1;
    end
  end
  assign wside_in = {g_tri, g.level, g.cx[PW-1:0], g.cy[PW-1:0]};  // t, level, tx, ty

  fxr_tile #(.S(S), .CW(CW), .EW(EW), .PW(PW), .LW(4)) tile_unit (
      .clk, .rst_n, .in_valid(issue), .in_ready(tile_in_ready), .in_a(g_tri.e.a),
      .in_b(g_tri.e.b), .in_c(g_tri.e.c), .in_bias(g_tri.e.bias), .in_tx(g.cx[PW-1:0]),
      .in_ty(g.cy[PW-1:0]), .in_log2_size(level_log2(32'(g.level))),
      .out_valid(tile_out_valid), .out_ready(tile_out_ready), .out_class(tile_class));
  fxr_fifo #(.W($bits(wside_in)), .D(4)) walk_side (
      .clk, .rst_n, .in_valid(issue), .in_ready(wside_in_ready), .in_data(wside_in),
      .out_valid(wside_valid), .out_ready(tile_out_valid && tile_out_ready),
      .out_data(wside_head), .count(wside_count));

  // The generator of a partial tile's children (fxr::rasterize's loop bounds).
  gen_t child_g;
  logic [GW-1:0] ch_m, ch_size, ch_bx, ch_by, ch_ex, ch_ey;
  assign ch_size = GW'(1) << level_log2(32'(wside_head.level));
  assign ch_m = ~((GW'(1) << level_log2(32'(wside_head.level) + 1)) - 1'b1);
  assign ch_bx = GW'(wside_head.t.e.box.x0) & ch_m;
  assign ch_by = GW'(wside_head.t.e.box.y0) & ch_m;
  assign ch_ex = GW'(wside_head.tx) + ch_size;
  assign ch_ey = GW'(wside_head.ty) + ch_size;
  always_comb begin
    child_g.level = wside_head.level + 2'd1;
    child_g.x0 = (GW'(wside_head.tx) > ch_bx) ? GW'(wside_head.tx) : ch_bx;
    child_g.y0 = (GW'(wside_head.ty) > ch_by) ? GW'(wside_head.ty) : ch_by;
    child_g.x1 = (ch_ex < GW'(wside_head.t.e.box.x1)) ? ch_ex : GW'(wside_head.t.e.box.x1);
    child_g.y1 = (ch_ey < GW'(wside_head.t.e.box.y1)) ? ch_ey : GW'(wside_head.t.e.box.y1);
    child_g.cx = child_g.x0;
    child_g.cy = child_g.y0;
  end

  // A tile's result: rejected, descended (a child generator), or handed to the tile FIFO.
  logic r_inside, r_accept, r_descend, r_to_fifo, r_pop, tilef_in_ready;
  logic [GW-1:0] r_size;
  tile_t r_tile;
  assign r_size = GW'(1) << level_log2(32'(wside_head.level));
  assign r_inside = GW'(wside_head.tx) >= GW'(wside_head.t.e.box.x0) &&
                    GW'(wside_head.ty) >= GW'(wside_head.t.e.box.y0) &&
                    GW'(wside_head.tx) + r_size <= GW'(wside_head.t.e.box.x1) &&
                    GW'(wside_head.ty) + r_size <= GW'(wside_head.t.e.box.y1);
  assign r_accept = tile_class == 2'd2 && r_inside;
  assign r_descend = tile_class != 2'd0 && !r_accept && has_children(wside_head.level);
  assign r_to_fifo = tile_class != 2'd0 && !r_descend;
  assign tile_out_ready = !r_to_fifo || tilef_in_ready;
  assign r_pop = tile_out_valid && tile_out_ready;
  assign r_tile = {wside_head.t, wside_head.tx, wside_head.ty,  // t, tx, ty, log2_size, accepted, in_box
                   level_log2(32'(wside_head.level)), r_accept, r_inside};

  always_ff @(posedge clk or negedge rst_n) begin
    if (!rst_n) begin
      sp <= '0;
      descend_inflight <= '0;
    end else begin
      logic [4:0] nsp;
      nsp = sp;
      if (issue) begin
        if (have_gen) begin
          if (gen_done) nsp = sp - 1'b1;
          else stack[sp[3:0]-1'b1] <= g_next;
        end else if (!gen_done) begin
          stack[0] <= g_next;
          nsp = 5'd1;
        end
      end
      if (r_pop && r_descend) begin
        stack[nsp[3:0]] <= child_g;
        nsp = nsp + 1'b1;
      end
      sp <= nsp;
      descend_inflight <= descend_inflight +
                          5'(issue && has_children(g.level)) -
                          5'(r_pop && has_children(wside_head.level));
    end
  end
  always_ff @(posedge clk) begin
    if (loading) cur <= tri_head;
  end

  tile_t tile_head;
  logic tilef_valid, tilef_pop;
  logic [$clog2(F_TILE+1)-1:0] tilef_count;
  fxr_fifo #(.W($bits(r_tile)), .D(F_TILE)) tile_fifo (
      .clk, .rst_n, .in_valid(tile_out_valid && r_to_fifo), .in_ready(tilef_in_ready),
      .in_data(r_tile), .out_valid(tilef_valid), .out_ready(tilef_pop), .out_data(tile_head),
      .count(tilef_count));

  // ======================= coverage: every quad position of a tile =======================
  typedef struct packed {
    plane_t        p;
    box_t          box;
    logic          accepted, in_box;
    logic [PW-1:0] qx, qy;
  } cside_t;
  typedef struct packed {
    plane_t        p;
    logic [PW-1:0] qx, qy;
    logic [3:0]    mask;
  } quad_t;

  tile_t ct;
  logic ct_valid;
  logic [10:0] cox, coy;  // the next quad's offset in the tile
  tile_t src;
  logic [10:0] ox, oy, nox, noy, tsize;
  logic c_issue, c_last, cov_in_ready, cside_in_ready, cov_out_valid, cov_out_ready, cside_valid;
  logic [3:0] cov_mask;
  cside_t cside_in, cside_head;
  logic [$clog2(4+1)-1:0] cside_count;
  logic [PW-1:0] c_qx, c_qy;

  assign src = ct_valid ? ct : tile_head;
  assign ox = ct_valid ? cox : '0;
  assign oy = ct_valid ? coy : '0;
  assign tsize = 11'(1) << src.log2_size;
  assign c_issue = (ct_valid || tilef_valid) && cov_in_ready && cside_in_ready;
  assign tilef_pop = c_issue && !ct_valid;
  always_comb begin
    nox = ox + 11'd2;
    noy = oy;
    c_last = 1'b0;
    if (nox >= tsize) begin
      nox = '0;
      noy = oy + 11'd2;
      c_last = noy >= tsize;
    end
  end
  assign c_qx = src.tx + PW'(ox);
  assign c_qy = src.ty + PW'(oy);
  assign cside_in = {src.t.p, src.t.e.box, src.accepted, src.in_box, c_qx, c_qy};  // p, box, accepted, in_box, qx, qy
  always_ff @(posedge clk or negedge rst_n) begin
    if (!rst_n) begin
      ct_valid <= 1'b0;
    end else if (c_issue) begin
      ct_valid <= !c_last;
    end
  end
  always_ff @(posedge clk) begin
    if (c_issue) begin
      if (!ct_valid) ct <= tile_head;
      cox <= nox;
      coy <= noy;
    end
  end

  fxr_coverage #(.S(S), .CW(CW), .EW(EW), .PW(PW)) cov_unit (
      .clk, .rst_n, .in_valid(c_issue), .in_ready(cov_in_ready), .in_a(src.t.e.a),
      .in_b(src.t.e.b), .in_c(src.t.e.c), .in_bias(src.t.e.bias), .in_qx(c_qx), .in_qy(c_qy),
      .out_valid(cov_out_valid), .out_ready(cov_out_ready), .out_mask(cov_mask));
  fxr_fifo #(.W($bits(cside_in)), .D(4)) cov_side (
      .clk, .rst_n, .in_valid(c_issue), .in_ready(cside_in_ready), .in_data(cside_in),
      .out_valid(cside_valid), .out_ready(cov_out_valid && cov_out_ready),
      .out_data(cside_head), .count(cside_count));

  // The pixels of quad (qx, qy) inside the bounding box (mask bit order of fxr::Quad).
  // (The box as its four bounds: Yosys 0.23 reads no struct-typed function arguments.)
  function automatic logic [3:0] box_mask(input logic [PW:0] x0, input logic [PW:0] y0,
                                          input logic [PW:0] x1, input logic [PW:0] y1,
                                          input logic [PW-1:0] qx, input logic [PW-1:0] qy);
    logic [PW:0] x, y;
    logic inx0, inx1, iny0, iny1;
    x = {1'b0, qx};
    y = {1'b0, qy};
    inx0 = x >= x0 && x < x1;
    inx1 = x + 1'b1 >= x0 && x + 1'b1 < x1;
    iny0 = y >= y0 && y < y1;
    iny1 = y + 1'b1 >= y0 && y + 1'b1 < y1;
    box_mask = {inx1 && iny1, inx0 && iny1, inx1 && iny0, inx0 && iny0};
  endfunction
  wire unused_ok = &{1'b0, cside_count};
  logic [3:0] q_mask;
  logic quadf_in_ready;
  assign q_mask = cside_head.accepted ? 4'hF :
                  cside_head.in_box ? cov_mask : (cov_mask & box_mask(cside_head.box.x0, cside_head.box.y0, cside_head.box.x1,
                                                          cside_head.box.y1, cside_head.qx, cside_head.qy));
  assign cov_out_ready = q_mask == 0 || quadf_in_ready;

  quad_t quad_head, quad_in;
  assign quad_in = {cside_head.p, cside_head.qx, cside_head.qy, q_mask};  // p, qx, qy, mask
  logic quadf_valid, quadf_pop;
  logic [$clog2(F_QUAD+1)-1:0] quadf_count;
  fxr_fifo #(.W($bits(quad_in)), .D(F_QUAD)) quad_fifo (
      .clk, .rst_n, .in_valid(cov_out_valid && q_mask != 0), .in_ready(quadf_in_ready),
      .in_data(quad_in),
      .out_valid(quadf_valid), .out_ready(quadf_pop), .out_data(quad_head),
      .count(quadf_count));

  // ======================= depth: four lanes against the depth buffer =======================
  logic [4*N-1:0] depth_mem[QWORDS];
  logic [4*CNTW-1:0] count_mem[QWORDS];
  logic [127:0] color_mem[QWORDS];

  /* verilator lint_off UNUSEDSIGNAL */  // the address keeps qx, qy's bits [FBL-1:1]
  function automatic logic [QAW-1:0] qaddr(input logic [PW-1:0] qx, input logic [PW-1:0] qy);
    qaddr = {qy[FBL-1:1], qx[FBL-1:1]};
  endfunction
  /* verilator lint_on UNUSEDSIGNAL */

  // The quads in the depth lanes, in order: a quad enters only when none of them covers one of
  // its pixels, so the stored value it reads is the last one written.
  localparam int INF = 8;
  logic [INF-1:0] inf_valid;
  logic [PW-1:0] inf_qx[INF], inf_qy[INF];
  logic [3:0] inf_mask[INF];
  logic [31:0] inf_color[INF], inf_id[INF];
  logic [2:0] inf_wr, inf_rd;
  logic hazard, d_accept, d_in_ready, d_out_valid, d_out_ready, d_out_pop, ropf_in_ready;
  always_comb begin
    hazard = 1'b0;
    for (int i = 0; i < INF; i++)
      if (inf_valid[i] && inf_qx[i] == quad_head.qx && inf_qy[i] == quad_head.qy &&
          (inf_mask[i] & quad_head.mask) != 0)
        hazard = 1'b1;
  end
  assign d_accept = quadf_valid && !hazard && d_in_ready && !inf_valid[inf_wr];
  assign quadf_pop = d_accept;

  logic [QAW-1:0] d_addr;
  logic [4*N-1:0] d_stored;
  assign d_addr = qaddr(quad_head.qx, quad_head.qy);
  assign d_stored = depth_mem[d_addr];

  logic [3:0] lane_in_ready, lane_out_valid, lane_pass;
  logic [4*N-1:0] lane_value;
  for (genvar i = 0; i < 4; i++) begin : lane
    logic [N-1:0] z_unused;
    fxr_depth #(.S(S), .N(N), .F32(F32), .ZF(ZF), .P(P), .RNE(RNE), .ZW(ZW), .DW(DW), .XW(XW),
                .PW(PW)) unit (
        .clk, .rst_n, .in_valid(d_accept), .in_ready(lane_in_ready[i]),
        .in_z0(quad_head.p.z0), .in_dzdx(quad_head.p.dzdx), .in_dzdy(quad_head.p.dzdy),
        .in_x_ref(quad_head.p.x_ref), .in_y_ref(quad_head.p.y_ref),
        .in_zmin(quad_head.p.zmin), .in_zmax(quad_head.p.zmax),
        .in_px(quad_head.qx + PW'(i & 1)), .in_py(quad_head.qy + PW'(i >> 1)),
        .in_stored(d_stored[i*N +: N]), .in_func(cfg_func), .in_write(cfg_write),
        .out_valid(lane_out_valid[i]), .out_ready(d_out_ready), .out_z(z_unused),
        .out_pass(lane_pass[i]), .out_value(lane_value[i*N +: N]));
  end
  assign d_in_ready = &lane_in_ready;
  assign d_out_valid = &lane_out_valid;

  logic [3:0] d_live;
  assign d_live = lane_pass & inf_mask[inf_rd];
  assign d_out_ready = d_live == 0 || ropf_in_ready;
  assign d_out_pop = d_out_valid && d_out_ready;

  always_ff @(posedge clk or negedge rst_n) begin
    if (!rst_n) begin
      inf_valid <= '0;
      inf_wr <= '0;
      inf_rd <= '0;
    end else begin
      if (d_accept) inf_wr <= inf_wr + 1'b1;
      if (d_out_pop) inf_rd <= inf_rd + 1'b1;
      for (int i = 0; i < INF; i++) begin
        if (d_accept && inf_wr == 3'(i)) inf_valid[i] <= 1'b1;
        else if (d_out_pop && inf_rd == 3'(i)) inf_valid[i] <= 1'b0;
      end
    end
  end
  always_ff @(posedge clk) begin
    if (d_accept) begin
      inf_qx[inf_wr] <= quad_head.qx;
      inf_qy[inf_wr] <= quad_head.qy;
      inf_mask[inf_wr] <= quad_head.mask;
      inf_color[inf_wr] <= quad_head.p.color;
      inf_id[inf_wr] <= quad_head.p.id;
    end
  end

  // Memory writes: the harness's port, the coverage counts on entry, the depth on exit.
  logic [QAW-1:0] w_addr;
  assign w_addr = qaddr(inf_qx[inf_rd], inf_qy[inf_rd]);
  always_ff @(posedge clk) begin
    if (dbg_we) begin
      depth_mem[dbg_addr] <= dbg_wdepth;
      count_mem[dbg_addr] <= '0;
    end else begin
      if (d_accept) begin
        logic [4*CNTW-1:0] cnt;
        cnt = count_mem[d_addr];
        for (int i = 0; i < 4; i++)
          if (quad_head.mask[i]) cnt[i*CNTW +: CNTW] = cnt[i*CNTW +: CNTW] + 1'b1;
        count_mem[d_addr] <= cnt;
      end
      if (d_out_pop && cfg_write) begin
        logic [4*N-1:0] d;
        d = depth_mem[w_addr];
        for (int i = 0; i < 4; i++)
          if (d_live[i]) d[i*N +: N] = lane_value[i*N +: N];
        depth_mem[w_addr] <= d;
      end
    end
  end

  assign ev_valid = d_out_pop;
  assign ev_qx = inf_qx[inf_rd];
  assign ev_qy = inf_qy[inf_rd];
  assign ev_covered = inf_mask[inf_rd];
  assign ev_live = d_live;
  assign ev_id = inf_id[inf_rd];

  // ======================= rop: the flat colour into the live pixels =======================
  typedef struct packed {
    logic [PW-1:0] qx, qy;
    logic [3:0]    live;
    logic [31:0]   color;
  } rop_t;
  rop_t rop_head, rop_in;
  assign rop_in = {inf_qx[inf_rd], inf_qy[inf_rd], d_live, inf_color[inf_rd]};  // qx, qy, live, color
  logic ropf_valid;
  logic [$clog2(F_ROP+1)-1:0] ropf_count;
  fxr_fifo #(.W($bits(rop_in)), .D(F_ROP)) rop_fifo (
      .clk, .rst_n, .in_valid(d_out_valid && d_live != 0), .in_ready(ropf_in_ready),
      .in_data(rop_in),
      .out_valid(ropf_valid), .out_ready(1'b1), .out_data(rop_head), .count(ropf_count));
  always_ff @(posedge clk) begin
    if (dbg_we) begin
      color_mem[dbg_addr] <= dbg_wcolor;
    end else if (ropf_valid) begin
      logic [127:0] c;
      c = color_mem[qaddr(rop_head.qx, rop_head.qy)];
      for (int i = 0; i < 4; i++)
        if (rop_head.live[i]) c[i*32 +: 32] = rop_head.color;
      color_mem[qaddr(rop_head.qx, rop_head.qy)] <= c;
    end
  end

  assign dbg_rdepth = depth_mem[dbg_addr];
  assign dbg_rcolor = color_mem[dbg_addr];
  assign dbg_rcount = count_mem[dbg_addr];

  // ======================= counters =======================
  assign idle = !trif_valid && !have_gen && !wside_valid && !tilef_valid && !ct_valid &&
                !cside_valid && !quadf_valid && inf_valid == 0 && !ropf_valid;
  assign fifo_counts = {8'(ropf_count), 8'(quadf_count), 8'(tilef_count), 8'(trif_count)};
  always_ff @(posedge clk or negedge rst_n) begin
    if (!rst_n) begin
      ctr_in_busy <= '0;
      ctr_in_stall <= '0;
      ctr_walk_busy <= '0;
      ctr_walk_stall <= '0;
      ctr_walk_starve <= '0;
      ctr_cov_busy <= '0;
      ctr_cov_stall <= '0;
      ctr_cov_starve <= '0;
      ctr_dep_busy <= '0;
      ctr_dep_stall <= '0;
      ctr_dep_starve <= '0;
      ctr_dep_hazard <= '0;
      ctr_rop_busy <= '0;
      ctr_rop_starve <= '0;
    end else begin
      ctr_in_busy <= ctr_in_busy + 32'(in_valid && in_ready);
      ctr_in_stall <= ctr_in_stall + 32'(in_valid && !in_ready);
      ctr_walk_busy <= ctr_walk_busy + 32'(issue || walk_empty_tri);
      ctr_walk_stall <= ctr_walk_stall + 32'(tile_out_valid && !tile_out_ready);
      ctr_walk_starve <= ctr_walk_starve + 32'(!have_gen && !trif_valid);
      ctr_cov_busy <= ctr_cov_busy + 32'(c_issue);
      ctr_cov_stall <= ctr_cov_stall + 32'(cov_out_valid && !cov_out_ready);
      ctr_cov_starve <= ctr_cov_starve + 32'(!ct_valid && !tilef_valid);
      ctr_dep_busy <= ctr_dep_busy + 32'(d_accept);
      ctr_dep_stall <= ctr_dep_stall + 32'(d_out_valid && !d_out_ready);
      ctr_dep_starve <= ctr_dep_starve + 32'(!quadf_valid);
      ctr_dep_hazard <= ctr_dep_hazard + 32'(quadf_valid && hazard);
      ctr_rop_busy <= ctr_rop_busy + 32'(ropf_valid);
      ctr_rop_starve <= ctr_rop_starve + 32'(!ropf_valid);
    end
  end
endmodule
