"""The shipped FMUs carry a binary for every platform, each small and
stripped, and each exports exactly the FMI 2.0 and FMI 3.0 functions.

GearPair.fmu carries binaries/linux64/GearPair.so and
binaries/win64/GearPair.dll; GearPair-fmi3.fmu carries
binaries/x86_64-linux/GearPair.so, binaries/x86_64-windows/GearPair.dll and
binaries/aarch64-linux/GearPair.so (FMI 2.0 names no ARM platform;
docs/fmi.md, Platforms). Both FMUs carry the same library per platform: the
physics core and the FMI layer, no study code, built without debug info and
without a symbol table beyond the exported fmi2* and fmi3* functions
(Cargo.toml's release profile). The standard allows an FMU's binary to
export more than its own interface's functions; one library keeps the two
FMUs one build (docs/fmi.md). The fmi3* list is read from fmpy's copy of the
standard's fmi3Functions.h: every function of the header is exported. ELF
and PE files are read here directly, so no cross binutils are needed.
"""
from __future__ import annotations

import re
import shutil
import struct
import subprocess
import zipfile
from pathlib import Path

import fmpy
import pytest

# GearPair.fmu with its two platforms (at most 1.5 MB); the FMI
# 3.0 one with its three; each library.
FMU_MAX_BYTES = {"gearpair_fmu": 1_500_000, "gearpair_fmu3": 2_000_000}
LIB_MAX_BYTES = 2 * 1024 * 1024

FMI2_FUNCTIONS = sorted("""
fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate fmi2FreeInstance
fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode fmi2Terminate fmi2Reset
fmi2GetReal fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal fmi2SetInteger fmi2SetBoolean
fmi2SetString fmi2GetFMUstate fmi2SetFMUstate fmi2FreeFMUstate fmi2SerializedFMUstateSize
fmi2SerializeFMUstate fmi2DeSerializeFMUstate fmi2GetDirectionalDerivative fmi2SetRealInputDerivatives
fmi2GetRealOutputDerivatives fmi2DoStep fmi2CancelStep fmi2GetStatus fmi2GetRealStatus
fmi2GetIntegerStatus fmi2GetBooleanStatus fmi2GetStringStatus
""".split())

SO = "binaries/linux64/GearPair.so"
SO3 = "binaries/x86_64-linux/GearPair.so"
DLL = "binaries/win64/GearPair.dll"
DLL3 = "binaries/x86_64-windows/GearPair.dll"
ARM3 = "binaries/aarch64-linux/GearPair.so"
BINARIES = {"gearpair_fmu": [SO, DLL], "gearpair_fmu3": [SO3, DLL3, ARM3]}


def fmi3_functions():
    """Every function fmi3Functions.h declares (FMI3_Export lines)."""
    header = Path(fmpy.__file__).parent / "c-code" / "fmi3Functions.h"
    names = re.findall(r"^FMI3_Export\s+\w+TYPE\s+(fmi3\w+);", header.read_text(), re.M)
    assert len(names) == 75, names
    return sorted(names)


@pytest.mark.parametrize("fmu_fixture", ["gearpair_fmu", "gearpair_fmu3"])
def test_fmus_carry_every_platform_and_stay_small(request, fmu_fixture):
    fmu = request.getfixturevalue(fmu_fixture)
    size = fmu.stat().st_size
    assert size <= FMU_MAX_BYTES[fmu_fixture], f"{fmu.name} is {size} bytes, at most {FMU_MAX_BYTES[fmu_fixture]}"
    with zipfile.ZipFile(fmu) as z:
        carried = sorted(n for n in z.namelist() if n.startswith("binaries/") and not n.endswith("/"))
        assert carried == sorted(BINARIES[fmu_fixture]), carried
        for name in carried:
            n = z.getinfo(name).file_size
            assert n <= LIB_MAX_BYTES, f"{name} is {n} bytes, at most {LIB_MAX_BYTES}"


def test_both_fmus_carry_the_same_library_per_platform(gearpair_fmu, gearpair_fmu3):
    with zipfile.ZipFile(gearpair_fmu) as a, zipfile.ZipFile(gearpair_fmu3) as b:
        assert a.read(SO) == b.read(SO3)
        assert a.read(DLL) == b.read(DLL3)


# ---- ELF (both Linux libraries) ----


def elf_sections(data: bytes) -> dict[str, tuple[int, int, int, int]]:
    """Section name -> (type, offset, size, link) of a 64-bit little-endian ELF."""
    assert data[:4] == b"\x7fELF" and data[4] == 2 and data[5] == 1, "not a 64-bit little-endian ELF"
    shoff, = struct.unpack_from("<Q", data, 0x28)
    shentsize, shnum, shstrndx = struct.unpack_from("<HHH", data, 0x3A)
    raw = [struct.unpack_from("<IIQQQQIIQQ", data, shoff + i * shentsize) for i in range(shnum)]
    strtab = raw[shstrndx]
    def name(off):
        start = strtab[4] + off
        return data[start : data.index(b"\0", start)].decode()
    return {name(r[0]): (r[1], r[4], r[5], r[6]) for r in raw}


def elf_exports(data: bytes) -> list[str]:
    """The defined global function symbols of .dynsym."""
    sec = elf_sections(data)
    _, off, size, link = sec[".dynsym"]
    str_off = list(sec.values())[link][1]
    names = []
    for i in range(size // 24):
        st_name, st_info, _, st_shndx = struct.unpack_from("<IBBH", data, off + i * 24)
        if st_shndx != 0 and st_info >> 4 == 1 and st_info & 0xF == 2:  # defined, GLOBAL, FUNC
            names.append(data[str_off + st_name : data.index(b"\0", str_off + st_name)].decode())
    return sorted(names)


# ---- PE (the Windows DLL) ----


def pe_headers(data: bytes):
    """(number of COFF symbols, section names, [(virtual address, size, raw offset)], export directory RVA)."""
    pe = struct.unpack_from("<I", data, 0x3C)[0]
    assert data[pe : pe + 4] == b"PE\0\0", "not a PE file"
    machine, nsec, _, _, nsyms, opt_size, _ = struct.unpack_from("<HHIIIHH", data, pe + 4)
    assert machine == 0x8664, f"machine {machine:#x}, not x86-64"
    opt = pe + 24
    assert struct.unpack_from("<H", data, opt)[0] == 0x20B, "not PE32+"
    export_rva = struct.unpack_from("<I", data, opt + 112)[0]
    names, secs = [], []
    for i in range(nsec):
        h = opt + opt_size + 40 * i
        names.append(data[h : h + 8].rstrip(b"\0").decode())
        vsize, va, _, raw = struct.unpack_from("<IIII", data, h + 8)
        secs.append((va, vsize, raw))
    return nsyms, names, secs, export_rva


def pe_exports(data: bytes) -> list[str]:
    _, _, secs, export_rva = pe_headers(data)
    def at(rva):
        for va, size, raw in secs:
            if va <= rva < va + size:
                return raw + rva - va
        raise AssertionError(f"RVA {rva:#x} in no section")
    n_names, _, names_rva = struct.unpack_from("<III", data, at(export_rva) + 24)[0:3]
    out = []
    for i in range(n_names):
        p = at(struct.unpack_from("<I", data, at(names_rva) + 4 * i)[0])
        out.append(data[p : data.index(b"\0", p)].decode())
    return sorted(out)


def read(fmu_dir: Path, name: str) -> bytes:
    return (fmu_dir / name).read_bytes()


@pytest.mark.parametrize("name", [SO, ARM3])
def test_linux_libraries_are_stripped(gearpair_dir, gearpair3_dir, name):
    data = read(gearpair_dir if name == SO else gearpair3_dir, name)
    sections = elf_sections(data)
    debug = [s for s in sections if s.startswith(".debug")]
    assert not debug, f"debug sections in {name}: {debug}"
    assert ".symtab" not in sections, f"{name} has a symbol table"


def test_windows_library_is_stripped(gearpair_dir):
    nsyms, names, _, _ = pe_headers(read(gearpair_dir, DLL))
    assert nsyms == 0, f"{DLL} has {nsyms} COFF symbols"
    # Long section names (/4, /19, ...) are the .debug_* sections of gcc and lld.
    assert not [n for n in names if n.startswith(("/", ".debug"))], names


def test_libraries_export_exactly_the_fmi2_and_fmi3_functions(gearpair_dir, gearpair3_dir):
    want = sorted(FMI2_FUNCTIONS + fmi3_functions())
    assert elf_exports(read(gearpair_dir, SO)) == want
    assert elf_exports(read(gearpair3_dir, ARM3)) == want
    assert pe_exports(read(gearpair_dir, DLL)) == want
    # The ELF reader agrees with binutils where binutils can read the file.
    if shutil.which("nm"):
        out = subprocess.run(["nm", "-D", "--defined-only", str(gearpair_dir / SO)], capture_output=True, text=True, check=True).stdout
        assert sorted(line.split()[2] for line in out.splitlines() if len(line.split()) == 3) == want


@pytest.mark.parametrize("fmu_fixture", ["gearpair_fmu", "gearpair_fmu3"])
def test_fmpy_validate_fmu_finds_nothing(request, fmu_fixture):
    from fmpy.validation import validate_fmu

    problems = validate_fmu(str(request.getfixturevalue(fmu_fixture)))
    assert problems == [], problems
