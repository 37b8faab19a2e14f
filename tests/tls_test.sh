#!/usr/bin/env bash
# TLS end to end, with certificates made here by openssl: a TLS server answers
# a client that trusts its CA (the CLI and the Python client), refuses a
# plaintext client and one that does not trust it; with --tls_client_ca it
# also refuses a client without a certificate. Loopback only, bounded.
set -euo pipefail
bin=$1 source=$2
source "$(dirname "$0")/server_lib.sh"
cd "$tmp"

# A CA, a server certificate for 127.0.0.1, a client certificate, and a
# second CA that signed none of them.
ossl() { openssl "$@" 2>/dev/null; }
ossl req -x509 -newkey rsa:2048 -nodes -keyout ca.key -out ca.pem -days 1 -subj /CN=pomcpe-test-ca
ossl req -x509 -newkey rsa:2048 -nodes -keyout other.key -out other.pem -days 1 -subj /CN=other-ca
ossl req -newkey rsa:2048 -nodes -keyout server.key -out server.csr -subj /CN=127.0.0.1
printf 'subjectAltName=IP:127.0.0.1,DNS:localhost\n' > san.ext
ossl x509 -req -in server.csr -CA ca.pem -CAkey ca.key -CAcreateserial -out server.pem -days 1 -extfile san.ext
ossl req -newkey rsa:2048 -nodes -keyout client.key -out client.csr -subj /CN=pomcpe-test-client
ossl x509 -req -in client.csr -CA ca.pem -CAkey ca.key -CAcreateserial -out client.pem -days 1

cli() { timeout 30 "$bin/pomcpe" --server="$address" --timeout=5s "$@"; }

start_server --tls_cert=server.pem --tls_key=server.key
[ "$(cli health --tls_ca=ca.pem)" = SERVING ] || fail "TLS client"
session=$(cli create tiger --tls_ca=ca.pem)
cli plan "$session" --sims=100 --budget=0s --tls_ca=ca.pem | grep -q '^best action: ' || fail "TLS plan"
cli health >/dev/null 2>&1 && fail "a plaintext client was served by a TLS server"
cli health --tls_ca=other.pem >/dev/null 2>&1 && fail "a client that does not trust the CA got through"
/usr/bin/python3 - "$bin" "$source" "$address" <<'PY' || fail "Python TLS client"
import sys, os
bin_dir, source, address = sys.argv[1:]
sys.path.insert(0, os.path.join(bin_dir, "..", "python"))
from pomcpe import PomcpeClient
client = PomcpeClient(address, timeout_s=10, tls_ca="ca.pem")
assert [d.name for d in client.list_domains()][0] == "long_hallway"
client.close()
PY
stop_server

start_server --tls_cert=server.pem --tls_key=server.key --tls_client_ca=ca.pem
[ "$(cli health --tls_ca=ca.pem --tls_cert=client.pem --tls_key=client.key)" = SERVING ] \
  || fail "mutual TLS client"
cli health --tls_ca=ca.pem >/dev/null 2>&1 && fail "a client without a certificate got through"
stop_server

# Unusable files are refused at start, with the flag named.
"$bin/pomcpe-server" --address=127.0.0.1:0 --tls_cert=server.pem >/dev/null 2>err && fail "cert without key"
grep -q 'both --tls_cert and --tls_key' err || fail "message: $(cat err)"
"$bin/pomcpe-server" --address=127.0.0.1:0 --tls_cert=san.ext --tls_key=server.key >/dev/null 2>err \
  && fail "a non-PEM certificate"
grep -q 'not a PEM file' err || fail "message: $(cat err)"
echo "tls_test: ok"
