# What the services' logs of burst.sh say: join times and rejoins (the join check, absent with
# DSAA_DDS_JOIN_CHECK=off), and the pairs still unauthenticated 10 s after their discovery (each
# service reports those: Service::watch_peers), up to the stop.
import glob
import os
import re
import sys

out, n = sys.argv[1], int(sys.argv[2])
joins, rejoins, incomplete, stuck, made = [], 0, 0, [], []
for f in sorted(glob.glob(out + "/*.log")):
    me = os.path.basename(f)[:-4]
    for line in open(f, errors="replace"):
        if "state STOPPING" in line:
            break
        m = re.search(r"joined in ([0-9.]+) s, (\d+) peer\(s\) authenticated, (\d+) rejoin", line)
        if m:
            joins.append(float(m.group(1)))
            rejoins += int(m.group(3))
        if "made anew" in line:
            made.append(me + ": " + line.split("completed with ")[1].split(" (Fast")[0])
        if "joined with peers still" in line:
            incomplete += 1
        m = re.search(r"peer '([^']*)' (\w+) .* still not authenticated", line)
        if m:
            stuck.append(me + " <- " + m.group(1))
joins.sort()
if joins:
    print(f"joined {len(joins)}/{n}; join median {joins[len(joins) // 2]:.2f} s, max {joins[-1]:.2f} s; "
          f"rejoins {rejoins}; gave up {incomplete}")
    for m in made:
        print("  rejoin", m)
else:
    print("no join check")
print(f"pairs unauthenticated 10 s after discovery (service <- peer): {len(stuck)}", " ".join(stuck))
