# SPDX-License-Identifier: Apache-2.0
"""The cache directory: kernel and base image built once, serialized by flock."""

import fcntl
import os

from .common import log
from .initramfs import ensure_base
from .kernel import ensure_kernel, extract_vmlinux


class CacheLock:
    def __init__(self, cache):
        self.path = os.path.join(cache, ".lock")

    def __enter__(self):
        self.f = open(self.path, "w")
        try:
            fcntl.flock(self.f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            log("waiting for another vcanvm building the cache %s" % os.path.dirname(self.path))
            fcntl.flock(self.f, fcntl.LOCK_EX)
        return self

    def __exit__(self, *a):
        fcntl.flock(self.f, fcntl.LOCK_UN)
        self.f.close()


def prepare_cache(cache, kernel_deb):
    os.makedirs(cache, exist_ok=True)
    with CacheLock(cache):
        abi = ensure_kernel(cache, kernel_deb)
        extract_vmlinux(os.path.join(cache, "kernel", abi), abi)
        base = ensure_base(cache, abi)
    return abi, base
