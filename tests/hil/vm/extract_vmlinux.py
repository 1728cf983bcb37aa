#!/usr/bin/env python3
"""Extract the uncompressed ELF vmlinux from a compressed kernel image (bzImage/vmlinuz).

Same approach as the kernel's scripts/extract-vmlinux: look for the magic bytes
of each supported compression format, try to decompress from every offset where
the magic occurs, and keep the first result that is an ELF file.

gzip, xz, lzma and bzip2 use the Python standard library; zstd, lz4 and lzop
fall back to the command-line tools if they are installed.

Usage: extract_vmlinux.py VMLINUZ OUT_VMLINUX
"""
import bz2
import gzip  # noqa: F401  (zlib is used directly; gzip kept for clarity)
import lzma
import shutil
import subprocess
import sys
import zlib

ELF_MAGIC = b"\x7fELF"


def _gzip(data):
    d = zlib.decompressobj(16 + zlib.MAX_WBITS)  # gzip wrapper; trailing data is ignored
    return d.decompress(data)


def _xz(data):
    return lzma.LZMADecompressor(format=lzma.FORMAT_XZ).decompress(data)


def _lzma(data):
    return lzma.LZMADecompressor(format=lzma.FORMAT_ALONE).decompress(data)


def _bzip2(data):
    return bz2.BZ2Decompressor().decompress(data)


def _cli(*argv):
    def run(data):
        if shutil.which(argv[0]) is None:
            raise RuntimeError(f"{argv[0]} not installed")
        # The tools complain about trailing garbage but still write the output.
        p = subprocess.run(list(argv), input=data, stdout=subprocess.PIPE,
                           stderr=subprocess.DEVNULL, check=False)
        return p.stdout
    return run


# (name, magic, decompressor) -- same magics as scripts/extract-vmlinux
FORMATS = [
    ("gzip", b"\x1f\x8b\x08", _gzip),
    ("xz", b"\xfd7zXZ\x00", _xz),
    ("bzip2", b"BZh", _bzip2),
    ("lzma", b"\x5d\x00\x00\x00", _lzma),
    ("lzo", b"\x89LZO", _cli("lzop", "-dc")),
    ("lz4", b"\x02\x21\x4c\x18", _cli("lz4", "-dc")),
    ("zstd", b"\x28\xb5\x2f\xfd", _cli("zstd", "-dcq")),
]


def extract(blob):
    if blob.startswith(ELF_MAGIC):
        return "none", blob
    for name, magic, fn in FORMATS:
        pos = blob.find(magic)
        while pos != -1:
            try:
                out = fn(blob[pos:])
            except Exception:  # wrong offset / corrupt stream: try the next one
                out = b""
            if out.startswith(ELF_MAGIC):
                return name, out
            pos = blob.find(magic, pos + 1)
    return None, None


def main(argv):
    if len(argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    with open(argv[1], "rb") as f:
        blob = f.read()
    name, out = extract(blob)
    if out is None:
        sys.stderr.write(f"extract_vmlinux: no compressed ELF kernel found in {argv[1]}\n")
        return 1
    with open(argv[2], "wb") as f:
        f.write(out)
    sys.stderr.write(f"extract_vmlinux: {name} stream -> {argv[2]} ({len(out)} bytes)\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
