#!/usr/bin/env python3
"""svd_check.py — hal_stm32f4_svd: every F4_ macro of hal/stm32f4/f4_regs.h agrees with
ST's SVD of the device, read at test time from the svd_data.zip of the pinned pyocd.

    svd_check.py --header f4_regs.h --svd-zip svd_data.zip [--svd STM32F41x.svd]

Grammar of the header (documented at its top): F4_<P>_BASE, F4_<P>_<R> =
(F4_<P>_BASE + off), F4_<P>_<R>_<F> = field mask, F4_<P>_<R>_<F>_POS = bit offset,
F4_<P>_<R>_<F>_<V> = a field value (fits the width). <P>, <R>, <F> are SVD names, matched
longest first; a field the SVD splits into one-bit fields F0, F1, ... (PLLM0..PLLM5) is
their union. Every F4_ macro must be one of these and agree, or the check names it.
Exit status: 0 all agree, 1 a macro differs or is unknown, 2 bad usage / missing file.
"""
import argparse
import re
import sys
import xml.etree.ElementTree as ET
import zipfile

DEFINE = re.compile(r"^\s*#define\s+(F4_[A-Z0-9_]+)\s+(.+?)\s*(/\*.*)?$")
NUM = re.compile(r"^(0[xX][0-9a-fA-F]+|[0-9]+)[uU]?$")
REGEXPR = re.compile(r"^\((F4_[A-Z0-9_]+_BASE)\s*\+\s*(0[xX][0-9a-fA-F]+|[0-9]+)[uU]?\)$")


def num(text):
    return int(text, 0)


def load_svd(zip_path, member):
    with zipfile.ZipFile(zip_path) as z:
        root = ET.fromstring(z.read(member))
    periph = {}
    for p in root.iter("peripheral"):
        periph[p.findtext("name")] = p
    out = {}
    for name, p in periph.items():
        src = p
        if p.get("derivedFrom"):
            src = periph[p.get("derivedFrom")]
        regs = {}
        for r in src.iter("register"):
            fields = {}
            for f in r.iter("field"):
                fields[f.findtext("name")] = (num(f.findtext("bitOffset")),
                                              num(f.findtext("bitWidth")))
            regs[r.findtext("name")] = (num(r.findtext("addressOffset")), fields)
        out[name] = (num(p.findtext("baseAddress")), regs)
    return out


def field_of(fields, name):
    """(offset, width) of field name, or of the union of its one-bit parts name0..nameN."""
    if name in fields:
        return fields[name]
    parts = sorted((fields[k][0] for k in fields
                    if re.fullmatch(re.escape(name) + r"\d+", k) and fields[k][1] == 1))
    if parts and parts == list(range(parts[0], parts[0] + len(parts))):
        return parts[0], len(parts)
    return None


def longest(prefixes, text):
    """Longest key k of prefixes with text == k or text starting with k + '_'."""
    best = None
    for k in prefixes:
        if (text == k or text.startswith(k + "_")) and (best is None or len(k) > len(best)):
            best = k
    return best


def check(macro, expr, svd, macros):
    body = macro[len("F4_"):]
    pname = longest(svd, body)
    if pname is None:
        return "no peripheral of that name in the SVD"
    base, regs = svd[pname]
    rest = body[len(pname) + 1:]
    if rest == "BASE":
        if not NUM.match(expr):
            return "base must be a number, got %s" % expr
        return None if num(expr.rstrip("uU")) == base else \
            "base 0x%08X, SVD %s at 0x%08X" % (num(expr.rstrip("uU")), pname, base)
    rname = longest(regs, rest)
    if rname is None:
        return "no register %s in SVD peripheral %s" % (rest, pname)
    roff, fields = regs[rname]
    rest = rest[len(rname) + 1:]
    if rest == "":
        m = REGEXPR.match(expr)
        if not m or m.group(1) != "F4_%s_BASE" % pname:
            return "register must be (F4_%s_BASE + offset), got %s" % (pname, expr)
        off = num(m.group(2))
        return None if off == roff else \
            "offset 0x%X, SVD %s.%s at 0x%X" % (off, pname, rname, roff)
    if not NUM.match(expr):
        return "field macro must be a number, got %s" % expr
    value = num(expr.rstrip("uU"))
    fname = None
    for cand in sorted({k.rstrip("0123456789") for k in fields} | set(fields), key=len,
                       reverse=True):
        if (rest == cand or rest.startswith(cand + "_")) and field_of(fields, cand):
            fname = cand
            break
    if fname is None:
        return "no field %s in SVD register %s.%s" % (rest, pname, rname)
    off, width = field_of(fields, fname)
    what = rest[len(fname) + 1:]
    where = "%s.%s.%s (bits %d..%d)" % (pname, rname, fname, off, off + width - 1)
    if what == "":
        mask = ((1 << width) - 1) << off
        return None if value == mask else "mask 0x%08X, SVD %s = 0x%08X" % (value, where, mask)
    if what == "POS":
        return None if value == off else "position %d, SVD %s" % (value, where)
    return None if value < (1 << width) else \
        "value %d does not fit %d bits of SVD %s" % (value, width, where)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--header", required=True)
    ap.add_argument("--svd-zip", required=True)
    ap.add_argument("--svd", default="STM32F41x.svd")
    a = ap.parse_args()
    try:
        svd = load_svd(a.svd_zip, a.svd)
        lines = open(a.header, encoding="utf-8").read().splitlines()
    except (OSError, KeyError, zipfile.BadZipFile, ET.ParseError) as exc:
        print("svd_check: %s" % exc, file=sys.stderr)
        return 2
    macros, bad = {}, []
    for n, line in enumerate(lines, 1):
        m = DEFINE.match(line)
        if m:
            macros[m.group(1)] = (m.group(2), n)
    if not macros:
        print("svd_check: %s: no F4_ macros" % a.header, file=sys.stderr)
        return 2
    for macro, (expr, n) in macros.items():
        why = check(macro, expr, svd, macros)
        if why:
            bad.append("%s:%d: %s: %s" % (a.header, n, macro, why))
    print("svd_check: %d F4_ macros of %s against %s: %d differ" %
          (len(macros), a.header, a.svd, len(bad)))
    for b in bad:
        print(b)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
