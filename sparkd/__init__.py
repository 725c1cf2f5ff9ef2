"""sparkd: a runtime for dual-system vision-language navigation (SPARK-VLN).

A slow VLM reasoner streams hidden states token by token to a fast flow-matching planner over
Eclipse Zenoh; see DESIGN.md. Importing this package is cheap: heavy modules (torch, zenoh) are
imported by the components that need them.
"""

__version__ = "0.1.0"
