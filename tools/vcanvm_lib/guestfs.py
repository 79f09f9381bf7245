# SPDX-License-Identifier: Apache-2.0
"""Guest paths: where a --file goes in the VM and which host files (with their shared libraries)
the overlay carries."""

import os

from .common import SetupError
from .elf import shared_libs

GUEST_WORK = "/work"
GUEST_BIN = "/work/bin"


def parse_file_spec(spec):
    if ":" in spec:
        host, guest = spec.rsplit(":", 1)
        if not guest:
            guest = None
    else:
        host, guest = spec, None
    if not os.path.exists(host):
        raise SetupError("--file %s: %s does not exist" % (spec, host))
    host = os.path.abspath(host)
    if guest is None:
        guest = ((GUEST_WORK if os.path.isdir(host) else GUEST_BIN) + "/" +
                 os.path.basename(host.rstrip("/")))
    elif guest.endswith("/"):
        guest = guest + os.path.basename(host.rstrip("/"))
    if not guest.startswith("/"):
        guest = GUEST_WORK + "/" + guest
    return host, os.path.normpath(guest)


def guest_abs(path):
    return os.path.normpath(path if path.startswith("/") else GUEST_WORK + "/" + path)


def collect_files(file_specs):
    """{guest path: host path} for the files, their directories' contents and their libraries."""
    files = {}
    elves = []
    for spec in file_specs:
        host, guest = parse_file_spec(spec)
        if os.path.isdir(host):
            for dp, dns, fns in os.walk(host):
                for fn in fns:
                    h = os.path.join(dp, fn)
                    files[os.path.join(guest, os.path.relpath(h, host))] = h
                    elves.append(h)
        else:
            files[guest] = host
            elves.append(host)
    for h in elves:
        for lib in shared_libs(h):
            files.setdefault(lib, os.path.realpath(lib))
    return files
