// fxr_tb_pkg — the golden vector layouts (vectors/README.md) of the default precision, as packed
// structs: a line of a vector file, $readmemh'd into a memory of this width, is one struct with
// the first field in the most significant bits. Widths: coverage Wc = 25, We = 48, V = 12;
// depth (D24) n + P + 1 = 53, Wd = 76, Wx = 24, N = 24; reciprocal M + 1 = R + 1 = 25.
package fxr_tb_pkg;
  typedef struct packed {
    logic [24:0] a;
    logic [24:0] b;
    logic [47:0] c;
    logic        bias;
  } edge_t;

  typedef struct packed {  // 325 bits in 82 hex digits: 3 bits of padding
    logic [2:0]  pad;
    edge_t       e0, e1, e2;
    logic [11:0] qx, qy;
    logic [3:0]  mask;     // out
  } coverage_vec_t;

  typedef struct packed {  // 327 bits in 82 hex digits: 1 bit of padding
    logic        pad;
    edge_t       e0, e1, e2;
    logic [11:0] tx, ty;
    logic [3:0]  log2_size;
    logic [1:0]  cls;      // out: 0 reject, 1 partial, 2 accept
  } tile_vec_t;

  typedef struct packed {  // 460 bits in 115 hex digits
    logic [52:0] z0;
    logic [75:0] dzdx, dzdy;
    logic [23:0] x_ref, y_ref;
    logic [52:0] zmin, zmax;
    logic [11:0] px, py;
    logic [23:0] stored;
    logic [2:0]  func;
    logic        write;
    logic [23:0] z;           // out
    logic        pass;        // out
    logic [23:0] new_stored;  // out
  } depth_vec_t;

  typedef struct packed {  // 50 bits in 13 hex digits: 2 bits of padding
    logic [1:0]  pad;
    logic [24:0] m;
    logic [24:0] r;  // out
  } recip_vec_t;

  localparam int MAX_VECTORS = 1 << 16;

  // Lines of a vector file that hold a vector (the format has nothing else, but be lenient
  // about a missing final newline).
  function automatic int count_lines(string path);
    int fd, n, r;
    string line;
    n = 0;
    fd = $fopen(path, "r");
    if (fd == 0) return -1;
    while (!$feof(fd)) begin
      r = $fgets(line, fd);
      if (r > 1 || (r == 1 && line != "\n")) n++;
    end
    $fclose(fd);
    return n;
  endfunction
endpackage
