"""Builds the relayplan package. The stubs are generated from ../../proto
(generate_stubs.py) before setuptools looks at the packages, so
`pip install client/python` works from the source tree without network:

    pip install --no-build-isolation --break-system-packages client/python   # Debian 12 system python
    python3 -m venv --system-site-packages env && env/bin/pip install --no-build-isolation client/python
"""
import os
import sys

from setuptools import setup

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from generate_stubs import generate  # noqa: E402

generate(os.environ.get("RELAYPLAN_PROTO_DIR", os.path.join(HERE, "..", "..", "proto")), HERE)

setup(packages=["relayplan", "relayplan.v1", "relayplan._googleapis.google.api",
                "relayplan._googleapis.google.rpc"])
