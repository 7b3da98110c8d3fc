# Position-loop weights × controller on the paper's lemniscate (docs/design.es
# x = y = 2.0 m, z = 1.0 m). 8 PID + 8 TG-ELQR runs.
,#
#   mambosim sweep scenarios/s/controllers/tgelqr.yaml.
  - controller: [tgelqr]
    controller.lqr.max_error.x: [1.0, 2.0md §4, §5).
#
# Each grid block is its own cartesian product (first key slowest, last fastest); the sweep is the
# union of the blocks, so each controller gets the keys it understands. TG-ELQR's weights follow
# Bryson's rulehts × controller on the paper's lemniscate (docs/design.es
# x = y = 2.0 m, z = 1.0 m). 8 PID + 8 TG-ELQR runs.
,#
#   mambosim sweep scenarios/s/controllers/tgelqr.yaml.
  - controller: [tgelqr]
    controller.lqr.max_error.x: [1.0, 2.0md §4, §5).
#
# Each grid block is its own cartesian product (first key slowest, last fastest); the sweep is the
# union of the blocks, so each controller gets the keys it understands. TG-ELQR's   mambosim sweep scenarios/s/controllers/: [0.5, 1.0]
