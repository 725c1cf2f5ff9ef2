# sparkd default configuration. It mirrors the defaults of the models in sparkd/config.py
# (tests/test_config.py checks they agree). Override with --config FILE, CLI flags, then
# SPARKD_* environment variables (SPARKD_API__PORT=8601; SPARKD_TOKEN sets api.token).
robot:
  id: robot0            # zenoh key chunk: [A-Za-z0-9_.-]{1,64}
  key_prefix: sparkd    # keys are {key_prefix}/{id}/obs, ..., {key_prefix}/clock
zenoh:
  mode: peer            # peer | client | router
  listen:
  - tcp/127.0.0.1:7447
  connect: []
  multicast_scouting: false   # on a robot network this is the switch
api:
  host: 127.0.0.1       # any non-loopback host requires SPARKD_TOKEN
  port: 8600
  token: null           # set through SPARKD_TOKEN, not in a file
  max_body_bytes: 1048576
clock:
  mode: wall            # wall | sim
  dt: 0.05              # sim tick, s
planner:
  period_s: 0.1         # plan every 0.1 s of clock time
  n_candidates: 16      # N_c
  euler_steps: 5        # J
  horizon: 12           # H waypoints
  waypoint_dt: 0.25     # s between waypoints
  traj_ttl_s: 0.5       # a trajectory older than this is not followed
  max_slot_age_s: 2.0   # older slots count as no guidance
  route: true           # PointNav: steer toward a waypoint on the robot's own-map route
  recovery: true        # with route: follow that route for a while when the robot stalls
  turn: false           # with route: turn in place while the route's waypoint lies behind
  layout_cost: 10.0     # with route: the layout prior's cost per metre through unseen walls (0 = off)
  layout_checkpoint: null  # layout prior folder (null = the shipped layout_prior)
  layout_block_p: 0.5   # with route: never-observed cells the prior calls wall (P >= this) block the route while a way round exists (null = off)
  layout_source: wall_lines  # the layout prior: wall_lines (seen walls go on straight through the unseen) or learned (layout_checkpoint)
  wall_lines_m: 8.0     # wall_lines: how far a seen wall is taken to go on (m)
  slot_turn: false      # slot goals: turn in place while the slots' intent is back / sharp (seek)
  intent_checkpoint: null  # intent probe folder (null = shipped intent_label, for bridge_label)
  slot_recovery: false  # slot goals: a stalled robot pressed against a seen obstacle steps off it
  walker_memory: true   # with route: re-pick tau* among the flow's candidates clear of the walkers seen
  walker_keep_s: 2.0    # walker_memory: how long a walker out of view is remembered (s)
  slot_walker_memory: false  # slot goals: the same re-pick, along tau*'s own way (opt-in)
  variant: fast         # shipped planner: fast (vector field distilled to width 64) | wide (128)
  checkpoint: null      # planner checkpoint folder (null = the shipped variant)
  critic_checkpoint: null  # safety critic checkpoint folder (null = shipped)
  compute_ahead: false  # sim clock: plan while the driver steps (benchmark workers set it)
reasoner:
  min_cycle_s: 0.5      # a cycle starts at most every 0.5 s (2 Hz under `zero`)
  max_tokens: 32
  frames: 8
  stream_layers: null   # decoder layers streamed; null = the model's default
  backend: embedded     # embedded | hf (a local transformers model, extra `hf`; docs/deploy.md)
  model_path: null      # embedded: a VLM checkpoint folder (null = shipped); hf: the model folder
  bridge_checkpoint: null    # null = the shipped bridge (embedded only; hf needs its own)
  meanpool_checkpoint: null  # the `meanpool` method's bridge, likewise
  device: cpu           # hf only, e.g. cuda
  dtype: float32        # hf only: float32 | float16 | bfloat16
  front_end: vlm        # vlm: the VLM says its own answer | seek: the detector + search front-end
                        # says it, teacher-forced through the VLM (embedded only; docs/models.md)
  detector_checkpoint: null  # seek: null = the shipped target detector
  seek_size_check: true   # seek: no stop at an object whose measured top does not fit the name
  seek_turn_clamp_deg: null  # seek: the answer names no heading further off (deg); null = as it lies
  seek_room_net: false    # seek: search toward / refuse estimates outside the named room (room recogniser)
  room_net_checkpoint: null  # seek_room_net: null = the shipped room recogniser
  seek_room_extents: false  # seek: refuse estimates in own-map rooms read whole as another kind
  seek_extents_hold: false  # seek_room_extents: hold such estimates, release when the read turns
  seek_route_memory: false  # seek: the route to an estimate starts on the explorer's map
  seek_wall_lines: false  # seek: the explorer's map predicts unseen stretches of seen walls
  seek_frontier_gain: 0.0  # seek: frontier search bonus, m per m of a frontier's length (max 3)
  seek_frontier_hold_m: 0.0  # seek: keep the current frontier unless another is this much cheaper
latency:
  model: zero           # zero | measured | profile:NAME (configs/latency/NAME.yaml)
  scale: 1.0            # multiplies measured costs
sim:
  camera_width: 128
  camera_height: 96
  fov_deg: 90.0
splits:                 # episode seeds, start <= seed < stop
  train:
    start: 0
    stop: 100000
  val:
    start: 100000
    stop: 110000
  test:
    start: 200000
    stop: 210000
bench:
  out: runs/bench
  workers: 1
models:
  asset_dir: null       # null = the checkpoints shipped in sparkd/assets
