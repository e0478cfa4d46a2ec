"""Builds motion_client with its gRPC stubs generated from proto/motion/v1/motion.proto.

The stubs are made at build time by Debian's protoc and grpc_python_plugin
(protobuf-compiler, protobuf-compiler-grpc), so the package always matches the
proto it was built from; nothing is downloaded.
"""
import os
import shutil
import subprocess

from setuptools import setup

HERE = os.path.dirname(os.path.abspath(__file__))
PROTO_ROOT = os.path.normpath(os.path.join(HERE, "..", "..", "proto"))
PROTO = os.path.join("motion", "v1", "motion.proto")


def generate_stubs():
    """motion_client/_proto/motion_pb2.py and motion_pb2_grpc.py from the proto."""
    out = os.path.join(HERE, "motion_client", "_proto")
    os.makedirs(out, exist_ok=True)
    plugin = shutil.which("grpc_python_plugin")
    protoc = shutil.which("protoc")
    if not plugin or not protoc:
        raise SystemExit("motion_client: protoc and grpc_python_plugin are needed (scripts/install-deps.sh)")
    subprocess.run([protoc, "-I" + PROTO_ROOT, "--python_out=" + out, "--grpc_out=" + out,
                    "--plugin=protoc-gen-grpc=" + plugin, os.path.join(PROTO_ROOT, PROTO)], check=True)
    # protoc writes motion/v1/motion_pb2*.py; the package keeps them as motion_client._proto.motion_pb2*.
    for name in ("motion_pb2.py", "motion_pb2_grpc.py"):
        path = os.path.join(out, "motion", "v1", name)
        with open(path) as f:
            text = f.read().replace("from motion.v1 import motion_pb2", "from motion_client._proto import motion_pb2")
        with open(os.path.join(out, name), "w") as f:
            f.write(text)
    shutil.rmtree(os.path.join(out, "motion"))
    with open(os.path.join(out, "__init__.py"), "w") as f:
        f.write('"""Generated from proto/motion/v1/motion.proto."""\n')


if os.path.exists(os.path.join(PROTO_ROOT, PROTO)):
    generate_stubs()
setup()
