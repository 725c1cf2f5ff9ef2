"""The FastAPI control plane: `create_app(settings)`; routes one module per resource."""

from sparkd.api.app import create_app

__all__ = ["create_app"]
