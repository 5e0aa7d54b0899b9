# The DDS Security handshake on the loopback, as docs/security.md ("Start-up") reads it: every
# DATA of a participant's stateless writer (entity 0x000201c3: the PKI-DH request, reply and
# final messages, sent in clear) and every SPDP announcement, one line each:
#   <time> <sender guid prefix> -> <destination participant> +Req|+Reply|+Final port <udp port> id <seq> rel <prefix>:<seq>
# Needs root (an AF_PACKET socket on lo).  /usr/bin/python3 handshake_sniff.py SECONDS OUTFILE
import socket
import struct
import sys
import time

duration, out = float(sys.argv[1]), sys.argv[2]
s = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.htons(0x0003))
s.bind(("lo", 0))
s.settimeout(0.5)
s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 64 << 20)
end = time.time() + duration
kinds = [b"+Req", b"+Reply", b"+Final"]
with open(out, "w") as f:
    while time.time() < end:
        try:
            pkt, addr = s.recvfrom(70000)
        except socket.timeout:
            continue
        if addr[2] == socket.PACKET_OUTGOING or len(pkt) < 62:
            continue
        ip = pkt[14:]
        if ip[9] != 17:
            continue
        ihl = (ip[0] & 15) * 4
        dport = struct.unpack(">H", ip[ihl + 2:ihl + 4])[0]
        udp = ip[ihl + 8:]
        if udp[:4] != b"RTPS":
            continue
        src = udp[8:20].hex()
        pos = 20
        while pos + 4 <= len(udp):
            sid, flags = udp[pos], udp[pos + 1]
            e = "<" if flags & 1 else ">"
            ln = struct.unpack(e + "H", udp[pos + 2:pos + 4])[0]
            body = udp[pos + 4:pos + 4 + ln] if ln else udp[pos + 4:]
            if sid == 0x15 and len(body) > 20:  # DATA
                wid = body[8:12]
                if wid == bytes([0, 2, 1, 0xC3]):
                    pl = body[4 + struct.unpack(e + "H", body[2:4])[0]:]
                    pe = "<" if pl[1] == 1 else ">"  # CDR_LE / CDR_BE
                    kind = next((k.decode() for k in kinds if k in pl), "?")
                    seq = struct.unpack(pe + "q", pl[20:28])[0]  # MessageIdentity: source GUID, int64
                    rel = struct.unpack(pe + "q", pl[44:52])[0]
                    f.write("%.3f %s -> %s %s port %d id %d rel %s:%d\n" % (
                        time.time(), src, pl[52:64].hex(), kind, dport, seq, pl[28:40].hex(), rel))
                elif wid == bytes([0, 1, 0, 0xC2]):
                    f.write("%.3f %s SPDP port %d\n" % (time.time(), src, dport))
            if ln == 0:
                break
            pos += 4 + ln
