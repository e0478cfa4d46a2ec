"""Python client of motiond (the motion service): classify carries, generate motions, stream frames.

    from motion_client import Client
    with Client("127.0.0.1:50051") as c:
        g = c.generate(weight="heavy", balance="balanced", seed=42, count=2)
        g.motions.shape            # (2, 32, 16, 3)
        c.classify("trial.csv")    # [{"weight": {"label": ..., "probabilities": {...}}, ...}]
"""
from motion_client.client import CANONICAL_MARKERS, Client, Generated, generator_version
from motion_client.errors import (Cancelled, DeadlineExceeded, FailedPrecondition, InvalidArgument, MotionError,
                                  NotFound, PermissionDenied, ResourceExhausted, ServerError, Unauthenticated,
                                  Unavailable)
from motion_client.vicon_csv import read_vicon_csv

__all__ = ["CANONICAL_MARKERS", "Cancelled", "Client", "DeadlineExceeded", "FailedPrecondition", "Generated",
           "InvalidArgument", "MotionError", "NotFound", "PermissionDenied", "ResourceExhausted", "ServerError",
           "Unauthenticated", "Unavailable", "generator_version", "read_vicon_csv"]
