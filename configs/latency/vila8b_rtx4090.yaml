# An 8B VLM (VILA/NaVILA class, SPARK-VLN's reasoner) on one RTX 4090.
# Derivation: the paper reports 0.788 s average wait-then-act (W-t-A) latency per reasoning cycle.
# With prefill ≈ 0.15 s and ≈ 0.03 s per generated token, a cycle of ~21 tokens costs
#   0.15 + 21 × 0.03 = 0.78 s  ≈ 0.788 s,
# and a streaming planner sees the first slots after 0.15 + 0.03 + bridge ≈ 0.18 s
# (the paper's 0.185 s per-update latency).
description: "8B VLM reasoner on RTX 4090, derived from SPARK-VLN's 0.788 s W-t-A latency"
prefill_s: 0.15   # image + prompt prefill, once per cycle
token_s: 0.03     # per generated token (hidden states streamed after each)
bridge_s: 0.001   # Sequence-to-Slot bridge over the hidden-state prefix
plan_s: 0.02      # flow-matching planner cycle (N_c = 16, J = 5, critic)
