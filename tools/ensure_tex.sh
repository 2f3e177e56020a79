#!/usr/bin/env bash
# Make sure latexmk and revtex4-1 (with apsrev4-1.bst) are available.
# Installs them with apt when running as root on a machine with apt-get; otherwise explains.
set -euo pipefail
PKGS="texlive-publishers latexmk"
have_tex() {
  command -v latexmk >/dev/null 2>&1 && command -v pdflatex >/dev/null 2>&1 \
    && kpsewhich revtex4-1.cls >/dev/null 2>&1 && kpsewhich apsrev4-1.bst >/dev/null 2>&1
}
if have_tex; then exit 0; fi
if [ "$(id -u)" = "0" ] && command -v apt-get >/dev/null 2>&1; then
  echo "ensure_tex: latexmk/revtex4-1 missing; installing Debian packages: $PKGS (--no-install-recommends, ~214 MB)"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends $PKGS >/dev/null
  have_tex && { echo "ensure_tex: TeX installed"; exit 0; }
  echo "ensure_tex: installation finished but revtex4-1/latexmk still not found" >&2
  exit 1
fi
echo "ensure_tex: the paper needs latexmk and revtex4-1 (apsrev4-1.bst)." >&2
echo "  On Debian/Ubuntu, as root: apt-get install -y --no-install-recommends $PKGS" >&2
exit 1
