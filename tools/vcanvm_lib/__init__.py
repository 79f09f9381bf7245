# SPDX-License-Identifier: Apache-2.0
"""vcanvm: run a command where SocketCAN exists, in a small qemu VM booting Debian's stock kernel
if the host kernel has none. The command line is tools/vcanvm (cli.py); tools/vcanvm.md has
the contract and the module layout:

    cli        the options, native or VM, the exit status
    native     the host kernel has SocketCAN and vcan: COMMAND runs on the host
    cache      the cache directory, built once under flock
    kernel     Debian's kernel package: resolve, download, unpack, the ELF vmlinux
    modules    the CAN modules in load order (dependencies first)
    initramfs  the base image (busybox, modules, guest.sh as /init) and the per-run overlay
    cpio       the cpio (newc) writer
    guestfs    guest paths of --file/--out and the host files an overlay carries
    elf        an ELF file's interpreter and shared libraries
    qemu       the qemu command line, supervision (timeout), the verdict and --out files
    console    the serial console parser (markers, output transfers, the result)
    common     exit statuses, SetupError, the stderr log, a quiet subprocess runner
    guest.sh   the guest's init script (PID 1)
"""
