#!/usr/bin/env python3
"""What a user's loader sees in a binary: a small reader of ELF, PE and Mach-O (fat) files.

    tools/binary_info.py FILE...     prints the table tools/package.py prints for the release zip

One reader for the release zip's table (tools/package.py) and its checks (tests/package), with no
tool to install: format and architecture, exported symbols, the shared libraries / DLLs / dylibs
it loads, the highest GLIBC and GLIBCXX symbol versions it needs, the C++ runtime (static unless
a shared one is loaded), the minimum OS it declares and, for Mach-O, whether each slice carries a
code signature (Apple Silicon kills unsigned code). Malformed files raise ValueError.
"""
import os
import struct
import sys

ELF_MACHINES = {62: "x86_64", 183: "arm64"}
PE_MACHINES = {0x8664: "x86_64", 0xAA64: "arm64"}
MACHO_CPUS = {0x01000007: "x86_64", 0x0100000C: "arm64"}
MACHO_PLATFORMS = {1: "macOS", 2: "iOS"}
CXX_RUNTIMES = ("libstdc++", "libc++", "libgcc_s")  # names of shared C++ runtimes (and GCC's helper)


class Slice:
    """One architecture's image (a Mach-O universal file has several)."""

    def __init__(self, arch):
        self.arch = arch
        self.exports = set()
        self.needed = []  # DT_NEEDED / imported DLLs / LC_LOAD_DYLIB, in file order
        self.glibc = None  # highest GLIBC_x.y needed, as a tuple
        self.glibcxx = None  # highest GLIBCXX_x.y.z needed
        self.min_os = ""
        self.signed = None  # Mach-O: has LC_CODE_SIGNATURE

    @property
    def cxx_runtime(self):
        shared = [n for n in self.needed if os.path.basename(n).lower().startswith(CXX_RUNTIMES)]
        return "dynamic (%s)" % ", ".join(os.path.basename(n) for n in shared) if shared else "static"


class Binary:
    def __init__(self, path, fmt, kind, slices):
        self.path = path
        self.format = fmt  # ELF, PE, Mach-O
        self.kind = kind  # library, program
        self.slices = slices
        self.size = os.path.getsize(path)


def _cstr(data, off):
    if off < 0 or off >= len(data):
        raise ValueError("string offset %d out of range" % off)
    end = data.find(b"\0", off)
    return data[off:end if end >= 0 else len(data)].decode("utf-8", "replace")


def _version(text):
    return tuple(int(p) for p in text.split(".") if p.isdigit())


# ELF (64-bit little-endian, what every Linux target here is)


def _elf(path, data):
    if data[4] != 2 or data[5] != 1:
        raise ValueError("%s: only 64-bit little-endian ELF is read" % path)
    e_type, e_machine = struct.unpack_from("<HH", data, 16)
    e_shoff, = struct.unpack_from("<Q", data, 40)
    e_shentsize, e_shnum = struct.unpack_from("<HH", data, 58)
    sections = []
    for i in range(e_shnum):
        off = e_shoff + i * e_shentsize
        _, sh_type, _, _, sh_offset, sh_size, sh_link, sh_info, _, sh_entsize = struct.unpack_from(
            "<IIQQQQIIQQ", data, off)
        sections.append((sh_type, sh_offset, sh_size, sh_link, sh_info, sh_entsize))
    one = Slice(ELF_MACHINES.get(e_machine, "machine %d" % e_machine))

    def strtab(index):
        return sections[index][1]

    for sh_type, off, size, link, info, entsize in sections:
        if sh_type == 11:  # SHT_DYNSYM
            names = strtab(link)
            for i in range(1, size // 24):
                st_name, st_info, st_other, st_shndx = struct.unpack_from("<IBBH", data, off + i * 24)
                bind = st_info >> 4
                if st_shndx != 0 and bind in (1, 2) and (st_other & 3) in (0, 3):  # defined, global/weak
                    one.exports.add(_cstr(data, names + st_name))
        elif sh_type == 6:  # SHT_DYNAMIC
            names = strtab(link)
            for i in range(size // 16):
                tag, val = struct.unpack_from("<qQ", data, off + i * 16)
                if tag == 0:
                    break
                if tag == 1:  # DT_NEEDED
                    one.needed.append(_cstr(data, names + val))
        elif sh_type == 0x6FFFFFFE:  # SHT_GNU_verneed: the symbol versions needed, per library
            names = strtab(link)
            pos = off
            for _ in range(info):
                _, cnt, _, aux, nxt = struct.unpack_from("<HHIII", data, pos)
                apos = pos + aux
                for _ in range(cnt):
                    _, _, _, vna_name, vna_next = struct.unpack_from("<IHHII", data, apos)
                    name = _cstr(data, names + vna_name)
                    for prefix, attr in (("GLIBC_", "glibc"), ("GLIBCXX_", "glibcxx")):
                        if name.startswith(prefix) and name[len(prefix):][:1].isdigit():
                            ver = _version(name[len(prefix):])
                            setattr(one, attr, max(getattr(one, attr) or ver, ver))
                    apos += vna_next
                pos += nxt
    if one.glibc:
        one.min_os = "glibc %s" % ".".join(map(str, one.glibc))
    # A program (PIE or not) names its loader in a PT_INTERP program header; a library does not.
    e_phoff, = struct.unpack_from("<Q", data, 32)
    e_phentsize, e_phnum = struct.unpack_from("<HH", data, 54)
    interp = any(struct.unpack_from("<I", data, e_phoff + i * e_phentsize)[0] == 3 for i in range(e_phnum))
    return Binary(path, "ELF", "library" if e_type == 3 and not interp else "program", [one])


# PE32+ (Windows x86_64)


def _pe(path, data):
    pe, = struct.unpack_from("<I", data, 0x3C)
    if data[pe:pe + 4] != b"PE\0\0":
        raise ValueError("%s: no PE signature" % path)
    machine, nsections = struct.unpack_from("<HH", data, pe + 4)
    opt_size, characteristics = struct.unpack_from("<HH", data, pe + 20)
    opt = pe + 24
    if struct.unpack_from("<H", data, opt)[0] != 0x20B:
        raise ValueError("%s: only PE32+ is read" % path)
    os_major, os_minor = struct.unpack_from("<HH", data, opt + 40)
    ndirs, = struct.unpack_from("<I", data, opt + 108)
    dirs = [struct.unpack_from("<II", data, opt + 112 + 8 * i) for i in range(min(ndirs, 16))]
    sec_table = opt + opt_size
    sections = [struct.unpack_from("<IIII", data, sec_table + 40 * i + 8) for i in range(nsections)]

    def off(rva):
        for vsize, vaddr, rawsize, rawptr in sections:
            if vaddr <= rva < vaddr + max(vsize, rawsize):
                return rva - vaddr + rawptr
        raise ValueError("%s: RVA %#x in no section" % (path, rva))

    one = Slice(PE_MACHINES.get(machine, "machine %#x" % machine))
    one.min_os = "Windows %d.%d" % (os_major, os_minor)
    if len(dirs) > 0 and dirs[0][0]:
        exp = off(dirs[0][0])
        nnames, _, names_rva = struct.unpack_from("<III", data, exp + 24)
        names = off(names_rva)
        for i in range(nnames):
            one.exports.add(_cstr(data, off(struct.unpack_from("<I", data, names + 4 * i)[0])))
    if len(dirs) > 1 and dirs[1][0]:
        imp = off(dirs[1][0])
        while True:
            name_rva = struct.unpack_from("<I", data, imp + 12)[0]
            if name_rva == 0:
                break
            one.needed.append(_cstr(data, off(name_rva)))
            imp += 20
    return Binary(path, "PE", "library" if characteristics & 0x2000 else "program", [one])


# Mach-O (64-bit, thin or universal)


def _uleb(data, pos):
    value = shift = 0
    while True:
        byte = data[pos]
        pos += 1
        value |= (byte & 0x7F) << shift
        shift += 7
        if byte < 0x80:
            return value, pos


def _export_trie(data, start, size):
    """Names in dyld's export trie (LC_DYLD_INFO(_ONLY) / LC_DYLD_EXPORTS_TRIE)."""
    names, stack, seen = set(), [(0, "")], set()
    while stack:
        node, prefix = stack.pop()
        if node in seen or node >= size:
            continue
        seen.add(node)
        pos = start + node
        info_size, pos = _uleb(data, pos)
        if info_size:
            names.add(prefix)
        pos += info_size
        children = data[pos]
        pos += 1
        for _ in range(children):
            end = data.index(b"\0", pos)
            label = data[pos:end].decode("utf-8", "replace")
            child, pos = _uleb(data, end + 1)
            stack.append((child, prefix + label))
    return names


def _c_names(symbols):
    """Mach-O symbol names carry a leading underscore; the C names are without it."""
    return {n[1:] if n.startswith("_") else n for n in symbols}


def _macho_slice(path, data, base):
    magic, cputype, _, filetype, ncmds, _ = struct.unpack_from("<IiiIII", data, base)
    if magic != 0xFEEDFACF:
        raise ValueError("%s: only 64-bit Mach-O is read" % path)
    one = Slice(MACHO_CPUS.get(cputype & 0xFFFFFFFF, "cpu %#x" % cputype))
    one.signed = False
    pos = base + 32
    for _ in range(ncmds):
        cmd, size = struct.unpack_from("<II", data, pos)
        if cmd in (0xC, 0x80000018, 0x8000001F, 0x80000023):  # LC_(LOAD|LOAD_WEAK|REEXPORT|LOAD_UPWARD)_DYLIB
            name_off, = struct.unpack_from("<I", data, pos + 8)
            one.needed.append(_cstr(data, pos + name_off))
        elif cmd == 0x32:  # LC_BUILD_VERSION
            platform, minos = struct.unpack_from("<II", data, pos + 8)
            one.min_os = "%s %d.%d" % (MACHO_PLATFORMS.get(platform, "platform %d" % platform), minos >> 16, (minos >> 8) & 0xFF)
        elif cmd == 0x24:  # LC_VERSION_MIN_MACOSX
            minos, = struct.unpack_from("<I", data, pos + 8)
            one.min_os = "macOS %d.%d" % (minos >> 16, (minos >> 8) & 0xFF)
        elif cmd == 0x1D:  # LC_CODE_SIGNATURE
            one.signed = True
        elif cmd in (0x22, 0x80000022):  # LC_DYLD_INFO(_ONLY): export_off, export_size at +40
            exp_off, exp_size = struct.unpack_from("<II", data, pos + 40)
            one.exports |= _c_names(_export_trie(data, base + exp_off, exp_size) if exp_size else ())
        elif cmd == 0x80000033:  # LC_DYLD_EXPORTS_TRIE
            exp_off, exp_size = struct.unpack_from("<II", data, pos + 8)
            one.exports |= _c_names(_export_trie(data, base + exp_off, exp_size) if exp_size else ())
        pos += size
    return one, filetype


def _macho(path, data):
    magic, = struct.unpack_from(">I", data, 0)
    if magic == 0xCAFEBABE:  # universal: big-endian fat header, one fat_arch per slice
        nslices, = struct.unpack_from(">I", data, 4)
        parsed = [_macho_slice(path, data, struct.unpack_from(">iiIII", data, 8 + 20 * i)[2]) for i in range(nslices)]
    else:
        parsed = [_macho_slice(path, data, 0)]
    kind = "library" if parsed[0][1] == 6 else "program"  # MH_DYLIB
    return Binary(path, "Mach-O", kind, [s for s, _ in parsed])


def read(path):
    """The Binary in `path` (ValueError when it is none of the formats)."""
    with open(path, "rb") as f:
        data = f.read()
    try:
        if data[:4] == b"\x7fELF":
            return _elf(path, data)
        if data[:2] == b"MZ":
            return _pe(path, data)
        if data[:4] in (b"\xca\xfe\xba\xbe", b"\xcf\xfa\xed\xfe"):
            return _macho(path, data)
    except (struct.error, IndexError) as e:
        raise ValueError("%s: truncated or malformed (%s)" % (path, e))
    raise ValueError("%s: not an ELF, PE or Mach-O file" % path)


COLUMNS = ("file", "size", "format", "arch", "GLIBC", "C++ runtime", "loads", "min OS")


def table_rows(named):
    """Rows of COLUMNS for (name, Binary) pairs; a universal file gets one row per slice."""
    rows = []
    for name, binary in named:
        for i, s in enumerate(binary.slices):
            glibc = ".".join(map(str, s.glibc)) if s.glibc else "-"
            if s.glibcxx:
                glibc += " GLIBCXX_" + ".".join(map(str, s.glibcxx))
            loads = ", ".join(os.path.basename(n) if binary.format != "Mach-O" else n for n in s.needed) or "-"
            arch = s.arch + (" (signed)" if s.signed else " (unsigned)" if s.signed is False else "")
            rows.append((name if i == 0 else "", str(binary.size) if i == 0 else "",
                         binary.format if i == 0 else "", arch, glibc, s.cxx_runtime, loads, s.min_os or "-"))
    return rows


def format_table(rows):
    widths = [max(len(str(r[i])) for r in rows + [COLUMNS]) for i in range(len(COLUMNS))]
    line = lambda r: "  ".join(str(c).ljust(w) for c, w in zip(r, widths)).rstrip()  # noqa: E731
    return "\n".join([line(COLUMNS), line(["-" * w for w in widths])] + [line(r) for r in rows])


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    print(format_table(table_rows([(p, read(p)) for p in sys.argv[1:]])))
