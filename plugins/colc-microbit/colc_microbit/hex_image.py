"""The .hex a micro:bit v1 takes on its USB drive: the MicroPython firmware with
the program in the firmware's file system: main.py, which it runs at start, and the
pieces main.py loads (program_pieces.py).

The format follows MicroPython for the micro:bit (v1.0.1, source/microbit/
filesystem.c), which the Debian firmware is built from: the file system is the
flash from the first 1 KB page after the firmware's code up to the scratch page
(a page whose first byte is 0xFD, at FS_END), in chunks of 128 bytes. A file's
first chunk starts with 0xFE, the offset of the file's end in its last chunk,
the name's length and the name; every later chunk starts with the index of the
one before (chunks are numbered from 1); each chunk's last byte is the index of
the next (0xFF: none). The `uflash` package writes the same format, but at the
addresses of the official firmware build, which is smaller than Debian's: the
file system would overlap Debian's code.
"""

from __future__ import annotations

from pathlib import Path

from commonlang.platform.errors import firmware_error

PAGE = 0x400
CHUNK = 128
FS_END = 0x3F800                 # the scratch page
SCRATCH_MARK = b"\xfd"
FILE_START = 0xFE
NO_CHUNK = 0xFF
ENTRY = "main.py"


def records(path: Path) -> list:
    """(address, data) of the data records of an Intel hex file."""
    found, base = [], 0
    for number, line in enumerate(path.read_text(encoding="ascii").splitlines(), 1):
        line = line.strip()
        if not line:
            continue
        if not line.startswith(":"):
            raise firmware_error(f"{path}:{number}: not an Intel hex record")
        raw = bytes.fromhex(line[1:])
        if sum(raw) & 0xFF:
            raise firmware_error(f"{path}:{number}: the record's checksum is wrong")
        size, address, kind, data = raw[0], int.from_bytes(raw[1:3], "big"), raw[3], raw[4:-1]
        if len(data) != size:
            raise firmware_error(f"{path}:{number}: the record's length is wrong")
        if kind == 0:
            found.append((base + address, data))
        elif kind == 4:
            base = int.from_bytes(data, "big") << 16
    return found


def code_end(path: Path) -> int:
    """Where the firmware's code ends in flash (the UICR and the like above 1 MB
    are no flash)."""
    return max(address + len(data) for address, data in records(path) if address < 0x100000)


def file_system(files: list[tuple[str, bytes]], start: int) -> bytes:
    """The file system image (from `start`) holding the files, one after another,
    their chunks numbered on from the file before."""
    chunks = []
    for name, content in files:
        head = bytes([FILE_START, 0, len(name)]) + name.encode()
        room = CHUNK - 2                   # a chunk's data, between its two links
        data = head[1:] + content          # the first chunk's marker is its head link
        pieces = [data[at:at + room] for at in range(0, len(data), room)] or [b""]
        first = len(chunks) + 1
        for index, piece in enumerate(pieces, first):
            link_back = FILE_START if index == first else index - 1
            link_on = index + 1 if index < first + len(pieces) - 1 else NO_CHUNK
            chunk = bytearray([link_back]) + piece.ljust(room, b"\xff") + bytes([link_on])
            chunks.append(chunk)
        chunks[first - 1][1] = len(pieces[-1])   # where the file ends in its last chunk
    image = b"".join(chunks)
    size = sum(len(content) for _, content in files)
    if start + len(image) > FS_END or len(chunks) >= NO_CHUNK - 1:
        raise firmware_error(f"the program does not fit the micro:bit's file system "
                             f"({size} bytes in {len(files)} files; "
                             f"{FS_END - start - CHUNK} at most)", code="E0808")
    return image


def hex_records(address: int, data: bytes) -> list:
    """Intel hex lines for data at address (16 bytes a record)."""
    lines, base = [], None
    for at in range(0, len(data), 16):
        here = address + at
        if here >> 16 != base:
            base = here >> 16
            lines.append(_record(0, 4, base.to_bytes(2, "big")))
        lines.append(_record(here & 0xFFFF, 0, data[at:at + 16]))
    return lines


def _record(address: int, kind: int, data: bytes) -> str:
    raw = bytes([len(data)]) + address.to_bytes(2, "big") + bytes([kind]) + data
    return ":" + (raw + bytes([(-sum(raw)) & 0xFF])).hex().upper()


def program_hex(firmware: Path, program: str | dict[str, str]) -> str:
    """The firmware's hex with `program` as main.py in its file system, or with
    each file of a {name: text} (main.py among them: what the firmware runs)."""
    files = program if isinstance(program, dict) else {ENTRY: program}
    start = (code_end(firmware) + PAGE - 1) // PAGE * PAGE
    contents = [(name, text.replace("\r\n", "\n").encode("utf-8"))
                for name, text in files.items()]
    lines = [line.strip() for line in firmware.read_text(encoding="ascii").splitlines()
             if line.strip()]
    end = lines.index(":00000001FF") if ":00000001FF" in lines else len(lines)
    added = hex_records(start, file_system(contents, start)) + \
        hex_records(FS_END, SCRATCH_MARK)
    return "\n".join(lines[:end] + added + [":00000001FF"]) + "\n"
