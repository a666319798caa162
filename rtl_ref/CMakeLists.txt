# SystemVerilog reference units and their Verilator harness arrive with the RTL issue.
