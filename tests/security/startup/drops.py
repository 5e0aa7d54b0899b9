# UDP datagrams the kernel dropped at the sockets of the given processes (receive buffer full):
# the drops column of /proc/net/udp for the socket inodes of /proc/<pid>/fd.
import os
import sys

inodes = set()
for pid in sys.argv[1:]:
    try:
        for fd in os.listdir(f"/proc/{pid}/fd"):
            try:
                link = os.readlink(f"/proc/{pid}/fd/{fd}")
            except OSError:
                continue
            if link.startswith("socket:["):
                inodes.add(link[8:-1])
    except OSError:
        pass
total = sockets = 0
for table in ("/proc/net/udp", "/proc/net/udp6"):
    for line in open(table).readlines()[1:]:
        f = line.split()
        if f[9] in inodes:
            total += int(f[12])
            sockets += int(f[12]) > 0
print(f"UDP datagrams dropped at these processes' sockets: {total} ({sockets} sockets)")
