description: IPOPT on the same trajectory problems (a peer for cross-checks)
plugin: ipopt
options:
  hessian: exact
