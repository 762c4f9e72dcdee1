"""Reads a run's signals.mf4 with nothing but the block tables of ASAM MDF 4.1 and checks
that it holds exactly what the same run's signals.csv holds: the same signals in the same
order, the same times, and for every sample the same value (the double the CSV text reads
back as, bit for bit; the same integer; the same boolean).

usage: mf4_matches_csv.py RUN_DIR     exit 0 and "N records" when they match
"""
import csv
import math
import struct
import sys
from decimal import Decimal


def block(data, at, expected):
    block_id, _, length, links = struct.unpack_from("<4s4sQQ", data, at)
    if block_id != b"##" + expected:
        sys.exit(f"offset {at}: {block_id!r}, expected ##{expected.decode()}")
    link_values = struct.unpack_from(f"<{links}Q", data, at + 24)
    return link_values, at + 24 + 8 * links, length


def text(data, at):
    _, start, length = block(data, at, b"TX")
    return data[start:at + length].split(b"\0", 1)[0].decode()


def main(run_dir):
    data = open(f"{run_dir}/signals.mf4", "rb").read()
    if data[0:8] != b"MDF     " or struct.unpack_from("<H", data, 28)[0] != 410:
        sys.exit("not a finished MDF 4.10 file")
    hd_links, _, _ = block(data, 64, b"HD")
    dg_links, dg_data, _ = block(data, hd_links[0], b"DG")
    if data[dg_data] != 0:
        sys.exit("record id size is not 0")
    cg_links, cg_data, _ = block(data, dg_links[1], b"CG")
    _, cycles, _, _, _, data_bytes, inval_bytes = struct.unpack_from("<QQHH4sII", data, cg_data)
    channels = []
    at = cg_links[1]
    while at:
        cn_links, cn_data, _ = block(data, at, b"CN")
        cn_type, sync, data_type, bit_offset, byte_offset, bits = struct.unpack_from("<BBBBII", data, cn_data)
        conversion = None
        if cn_links[4]:
            _, cc_data, _ = block(data, cn_links[4], b"CC")
            cc_type, _, _, _, count = struct.unpack_from("<BBHHH", data, cc_data)
            conversion = (cc_type,) + struct.unpack_from(f"<{count}d", data, cc_data + 24)
        channels.append((text(data, cn_links[2]), cn_type, sync, data_type, bit_offset, byte_offset, bits, conversion))
        at = cn_links[0]
    master = channels[0]
    if master[1:4] != (2, 1, 0) or master[5:7] != (0, 64) or master[7] != (1, 0.0, 1e-9):
        sys.exit(f"master channel is not uint64 nanoseconds at byte 0: {master}")
    dt_links, dt_data, dt_length = block(data, dg_links[2], b"DT")
    record = data_bytes + inval_bytes
    if dt_length - 24 != cycles * record:
        sys.exit(f"DT holds {dt_length - 24} bytes, {cycles} records of {record} need {cycles * record}")

    with open(f"{run_dir}/signals.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, rows = rows[0], rows[1:]
    names = [c[0] for c in channels[1:]]
    if header[1:] != names:
        sys.exit(f"signals differ: csv {header[1:]}, mf4 {names}")
    if len(rows) != cycles:
        sys.exit(f"{len(rows)} csv rows, {cycles} mf4 records")
    for r, row in enumerate(rows):
        base = dt_data + r * record
        ns = struct.unpack_from("<Q", data, base)[0]
        if Decimal(row[0]) * 10**9 != ns:
            sys.exit(f"row {r}: time {row[0]} s in csv, {ns} ns in mf4")
        for k, (name, _, _, data_type, bit_offset, byte_offset, bits, _) in enumerate(channels[1:], start=1):
            raw = struct.unpack_from("<Q", data, base + byte_offset)[0]
            field = row[k]
            if data_type == 4 and bits == 64:
                value = struct.unpack("<d", struct.pack("<Q", raw))[0]
                expected = float(field)
                same = (math.isnan(value) and math.isnan(expected)) or \
                    struct.pack("<d", value) == struct.pack("<d", expected)
            elif data_type == 2 and bits == 64:
                value = struct.unpack("<q", struct.pack("<Q", raw))[0]
                same = value == int(field)
            elif data_type == 0 and bits == 1 and bit_offset == 0:
                value = raw & 1
                same = value == int(field)
            else:
                sys.exit(f"{name}: unexpected layout data type {data_type}, {bits} bits")
            if not same:
                sys.exit(f"row {r} ({row[0]} s), {name}: csv {field}, mf4 {value!r}")
    print(f"{cycles} records")


if __name__ == "__main__":
    main(sys.argv[1])
