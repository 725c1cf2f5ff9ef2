# A 7B VLM (Qwen2-VL-7B, 4-bit) on an embedded Jetson AGX Orin: the on-robot deployment case.
# Roughly 4-5x slower than the RTX 4090 profile: prefill ≈ 0.6 s, ≈ 0.12 s per token, so a
# 21-token cycle costs 0.6 + 21 × 0.12 ≈ 3.1 s. The planner figure follows NavDP's ~0.27 s per
# inference on an Orin Nano, scaled down for a smaller flow planner on AGX Orin.
description: "7B VLM reasoner on Jetson AGX Orin (embedded), ~4x slower than vila8b_rtx4090"
prefill_s: 0.6
token_s: 0.12
bridge_s: 0.004
plan_s: 0.08
