"""Where a node's DDS sockets are bound, with the graph's environment (the Fast DDS profile of
config/dds/ and ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST), read from /proc as `ss -uapn` does.

What Fast DDS allows (docs/reliability.md, "DDS sockets"): every socket that receives RTPS
(discovery and user data, on the ports RTPS computes from the domain id) is bound to 127.0.0.1
and no multicast group is joined. rmw_fastrtps's LOCALHOST range adds an unspecified-address
discovery locator, for which Fast DDS opens two more sockets: send-only, ephemeral ports, never
announced to a peer. Nothing else may listen beyond loopback."""
from __future__ import annotations

import socket
import struct
from pathlib import Path

from rosharness import wait_for

from grasp_nodes.bringup import Graph, graph_env

PB, DG = 7400, 250                   # RTPS well-known ports: PB + DG * domain + offsets


def udp_sockets(pid: int) -> list[tuple[str, int]]:
    """(address, port) of every IPv4 UDP socket the process holds."""
    inodes = set()
    for fd in Path(f"/proc/{pid}/fd").iterdir():
        try:
            target = fd.readlink().as_posix()
        except OSError:
            continue
        if target.startswith("socket:["):
            inodes.add(target[8:-1])
    out = []
    for line in Path(f"/proc/{pid}/net/udp").read_text().splitlines()[1:]:
        f = line.split()
        if f[9] in inodes:
            ip_hex, port_hex = f[1].split(":")
            out.append((socket.inet_ntoa(struct.pack("<I", int(ip_hex, 16))), int(port_hex, 16)))
    return out


def test_a_node_listens_only_on_loopback(domain_id, tmp_path):
    g = Graph(graph_env(domain_id), tmp_path / "logs")
    p = g.start("cell_description")
    try:
        # the node is up (its participant and every endpoint made) once it logs "ready"
        log = tmp_path / "logs" / "cell_description.log"
        wait_for(lambda: "ready" in log.read_text(errors="replace") or p.poll() is not None, 30,
                 what="cell_description to start")
        assert p.poll() is None, log.read_text(errors="replace")
        rtps = range(PB + DG * domain_id, PB + DG * (domain_id + 1))
        socks = udp_sockets(p.pid)
        print(sorted(socks))
        on_rtps_ports = [(a, port) for a, port in socks if port in rtps]
        assert on_rtps_ports and all(a == "127.0.0.1" for a, _ in on_rtps_ports), on_rtps_ports
        assert not any(int(a.split(".")[0]) in range(224, 240) for a, _ in socks), socks      # no multicast
        beyond = [(a, port) for a, port in socks if not a.startswith("127.")]
        assert len(beyond) <= 2 and all(port >= 32768 for _, port in beyond), beyond     # the send-only pair
    finally:
        codes = g.stop()
    assert codes == {"cell_description": 0}, codes
