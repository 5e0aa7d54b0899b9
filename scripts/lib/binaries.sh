# Shared by scripts/compose.sh, scripts/install_aircraft.sh, tests/can_vm/run_vm.sh and tests/netns/netem_vm.sh (sourced).

# topology_binaries FILE...: the binaries (`binary:` keys) the topologies start, one per line, sorted.
topology_binaries() {
  cat "$@" | grep -oh 'binary: *[A-Za-z0-9_.-]*' | sed 's/binary: *//' | sort -u
}

# shared_libraries BIN...: every shared library ldd resolves for the binaries, the dynamic loader
# included (absolute paths as on this host), one per line, sorted.
shared_libraries() {
  # (ldd of several binaries heads each one's list with "BIN:"; the libraries are the tab-indented lines)
  ldd "$@" | awk '/^\t/ && $2 == "=>" && $3 ~ /^\// {print $3} /^\t\// {print $1}' | sort -u
}
