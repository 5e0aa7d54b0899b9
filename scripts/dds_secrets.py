#!/usr/bin/python3
"""Makes the DDS Security material of every identity with openssl (docs/security.md).

    scripts/dds_secrets.py [--out DIR] [--table FILE] [--rotate | --rotate-ca] [--without ID ...]

From the permissions table (deploy/security/permissions.yaml) it makes, in DIR (default
deploy/secrets/dds, git-ignored):
    ca.pem, ca.key               the CA (ECDSA P-256): identity CA and permissions CA
    governance.xml, .p7s         the domain rule, signed by the CA (S/MIME)
    <id>/cert.pem, key.pem       the identity's certificate (subject CN=dsaa.<id>) and key
    <id>/permissions.xml, .p7s   its grant from the table, signed by the CA
Idempotent: what exists and is current is kept. A certificate is remade when it is missing,
no longer verifies against the CA or expires within 30 days; governance and permissions when
the table, this script or the CA changed. --rotate makes new keys and certificates for every
identity (the CA stays: running services keep authenticating each other); --rotate-ca also a
new CA (every participant must then restart). Private keys are readable by their owner only.
"""
import argparse
import datetime
import hashlib
import os
import shutil
import subprocess
import sys
import tempfile

import yaml

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CURVE = "prime256v1"
CA_SUBJECT = "/CN=DSAA DDS CA"


def fail(msg):
    sys.exit("dds_secrets: error: " + msg)


def openssl(*args, stdin=None):
    r = subprocess.run(["openssl", *args], input=stdin, capture_output=True, text=True)
    if r.returncode != 0:
        fail("openssl " + " ".join(args[:2]) + " failed: " + r.stderr.strip())
    return r.stdout


def private_write(path, text):
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    with os.fdopen(fd, "w") as f:
        f.write(text)


def load_table(path):
    try:
        with open(path) as f:
            t = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as e:
        fail(f"{path}: {e}")
    if not isinstance(t, dict) or set(t) != {"validity_years", "domains", "identities"}:
        fail(f"{path}: needs exactly the keys validity_years, domains, identities")
    years = t["validity_years"]
    if not isinstance(years, int) or not 1 <= years <= 30:
        fail(f"{path}: validity_years must be an integer in [1, 30]")
    d = t["domains"]
    if not (isinstance(d, list) and len(d) == 2 and all(isinstance(x, int) for x in d) and 0 <= d[0] <= d[1] <= 232):
        fail(f"{path}: domains must be [min, max] within [0, 232]")
    ids = t["identities"]
    if not isinstance(ids, dict) or not ids:
        fail(f"{path}: identities must be a map of identity -> {{publish, subscribe}}")
    for name, g in ids.items():
        if not isinstance(name, str) or not name.replace("_", "").isalnum():
            fail(f"{path}: identity '{name}': letters, digits and _ only")
        if not isinstance(g, dict) or set(g) != {"publish", "subscribe"}:
            fail(f"{path}: identity '{name}' needs exactly publish and subscribe")
        for k in ("publish", "subscribe"):
            if not isinstance(g[k], list) or not all(isinstance(x, str) and x for x in g[k]):
                fail(f"{path}: identities.{name}.{k} must be a list of topic names or patterns")
    return t


def governance_xml(domains):
    # Nothing from an unauthenticated participant; discovery, liveliness and every topic's
    # submessages and payloads encrypted (AES-GCM), read and write access checked per topic.
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<!-- Made by scripts/dds_secrets.py (docs/security.md); signed copy: governance.p7s -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>{domains[0]}</min><max>{domains[1]}</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
"""


def permissions_xml(name, grant, domains, not_before, not_after):
    def topics(kind, names):
        if not names:
            return ""
        items = "".join(f"<topic>{n}</topic>" for n in names)
        return f"\n        <{kind}><topics>{items}</topics></{kind}>"

    publish = list(grant["publish"])
    if "dsaa/health" not in publish and "*" not in publish:
        publish.append("dsaa/health")  # every participant's runtime publishes its heartbeat
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<!-- Made by scripts/dds_secrets.py from deploy/security/permissions.yaml; signed copy: permissions.p7s -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="dsaa.{name}">
      <subject_name>CN=dsaa.{name}</subject_name>
      <validity><not_before>{not_before}</not_before><not_after>{not_after}</not_after></validity>
      <allow_rule>
        <domains><id_range><min>{domains[0]}</min><max>{domains[1]}</max></id_range></domains>{topics("publish", publish)}{topics("subscribe", grant["subscribe"])}
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
"""


def sign(xml_path, p7s_path, ca_pem, ca_key):
    openssl("smime", "-sign", "-in", xml_path, "-text", "-out", p7s_path, "-signer", ca_pem, "-inkey", ca_key)
    # What the access-control plugin does with it (a CA unfit for signing fails here, not later
    # as a participant that cannot be created).
    openssl("smime", "-verify", "-in", p7s_path, "-CAfile", ca_pem, "-out", os.devnull)


def cert_current(cert, ca_pem):
    if not os.path.exists(cert):
        return False
    r = subprocess.run(["openssl", "verify", "-CAfile", ca_pem, cert], capture_output=True, text=True)
    if r.returncode != 0:
        return False
    r = subprocess.run(["openssl", "x509", "-in", cert, "-noout", "-checkend", str(30 * 86400)], capture_output=True)
    return r.returncode == 0


def make_ca(out, days):
    with tempfile.TemporaryDirectory() as tmp:
        key = os.path.join(tmp, "ca.key")
        openssl("req", "-x509", "-newkey", "ec", "-pkeyopt", f"ec_paramgen_curve:{CURVE}", "-nodes", "-keyout", key,
                "-out", os.path.join(out, "ca.pem"), "-days", str(days), "-sha256", "-subj", CA_SUBJECT,
                "-addext", "basicConstraints=critical,CA:TRUE", "-addext", "keyUsage=critical,digitalSignature,keyCertSign,cRLSign")
        with open(key) as f:
            private_write(os.path.join(out, "ca.key"), f.read())


def make_identity(out, name, days, ca_pem, ca_key):
    d = os.path.join(out, name)
    os.makedirs(d, mode=0o700, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        key, csr, ext = (os.path.join(tmp, n) for n in ("key.pem", "req.csr", "ext.cnf"))
        openssl("req", "-new", "-newkey", "ec", "-pkeyopt", f"ec_paramgen_curve:{CURVE}", "-nodes", "-keyout", key,
                "-out", csr, "-subj", f"/CN=dsaa.{name}")
        with open(ext, "w") as f:
            f.write("basicConstraints=critical,CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n")
        serial = "0x" + os.urandom(12).hex()
        openssl("x509", "-req", "-in", csr, "-CA", ca_pem, "-CAkey", ca_key, "-set_serial", serial, "-days", str(days),
                "-sha256", "-extfile", ext, "-out", os.path.join(d, "cert.pem"))
        with open(key) as f:
            private_write(os.path.join(d, "key.pem"), f.read())


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.join(HERE, "deploy", "secrets", "dds"))
    ap.add_argument("--table", default=os.path.join(HERE, "deploy", "security", "permissions.yaml"))
    ap.add_argument("--rotate", action="store_true", help="new keys and certificates for every identity")
    ap.add_argument("--rotate-ca", action="store_true", help="a new CA, and everything it signs")
    ap.add_argument("--without", action="append", default=[], metavar="ID", help="leave this identity out")
    ap.add_argument("--quiet", action="store_true")
    a = ap.parse_args()
    if not shutil.which("openssl"):
        fail("openssl not found (Debian package openssl)")
    table = load_table(a.table)
    unknown = [w for w in a.without if w not in table["identities"]]
    if unknown:
        fail(f"--without {unknown[0]}: no such identity in {a.table}")
    days = 365 * table["validity_years"]
    out = a.out
    os.makedirs(out, mode=0o700, exist_ok=True)
    ca_pem, ca_key = os.path.join(out, "ca.pem"), os.path.join(out, "ca.key")
    made = []
    if a.rotate_ca or not (os.path.exists(ca_pem) and os.path.exists(ca_key)) or not cert_current(ca_pem, ca_pem):
        make_ca(out, days + 60)
        made.append("CA")
    with open(ca_pem, "rb") as f:
        ca_digest = hashlib.sha256(f.read()).hexdigest()
    with open(a.table, "rb") as f, open(os.path.abspath(__file__), "rb") as g:
        digest = hashlib.sha256(f.read() + g.read() + ca_digest.encode() + " ".join(sorted(a.without)).encode()).hexdigest()
    stamp = os.path.join(out, "stamp")
    signed_current = os.path.exists(stamp) and open(stamp).read().strip() == digest

    domains = table["domains"]
    if not signed_current or not os.path.exists(os.path.join(out, "governance.p7s")):
        gov = os.path.join(out, "governance.xml")
        with open(gov, "w") as f:
            f.write(governance_xml(domains))
        sign(gov, os.path.join(out, "governance.p7s"), ca_pem, ca_key)
        made.append("governance")
    now = datetime.datetime.now(datetime.timezone.utc).replace(microsecond=0, tzinfo=None)
    not_before = (now - datetime.timedelta(days=1)).isoformat()
    not_after = (now + datetime.timedelta(days=days)).isoformat()
    for name, grant in table["identities"].items():
        d = os.path.join(out, name)
        if name in a.without:
            if os.path.isdir(d):
                shutil.rmtree(d)
            continue
        cert = os.path.join(d, "cert.pem")
        if a.rotate or a.rotate_ca or not os.path.exists(os.path.join(d, "key.pem")) or not cert_current(cert, ca_pem):
            make_identity(out, name, days, ca_pem, ca_key)
            made.append(name)
        if not signed_current or not os.path.exists(os.path.join(d, "permissions.p7s")):
            p = os.path.join(d, "permissions.xml")
            with open(p, "w") as f:
                f.write(permissions_xml(name, grant, domains, not_before, not_after))
            sign(p, os.path.join(d, "permissions.p7s"), ca_pem, ca_key)
    # Identities no longer in the table lose their material.
    for entry in os.listdir(out):
        if os.path.isdir(os.path.join(out, entry)) and entry not in table["identities"]:
            shutil.rmtree(os.path.join(out, entry))
    with open(stamp, "w") as f:
        f.write(digest + "\n")
    if made and not a.quiet:
        print(f"dds_secrets: made {', '.join(made)} in {out}" + ("" if signed_current else "; signed governance and permissions"))


if __name__ == "__main__":
    main()
