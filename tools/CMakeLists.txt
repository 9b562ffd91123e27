# Host programs: table generation, the simulator front end, benchmarks.
