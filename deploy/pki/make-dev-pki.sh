#!/usr/bin/env bash
# A development PKI for fuzzynav's DDS Security (never for production: keys are unencrypted).
#
#   deploy/pki/make-dev-pki.sh [OUT_DIR]
#       (default: build/pki in a source tree, ./pki when installed)
#
# Creates, with openssl only:
#   OUT/identity_ca.pem       identity CA (signs participant certificates)
#   OUT/permissions_ca.pem    permissions CA (signs governance and permissions)
#   OUT/governance.p7s        config/security/governance.xml, S/MIME-signed
#   OUT/<name>/cert.pem key.pem permissions.xml permissions.p7s
#       for fuzzynavd (daemon), robot1, robot2 (robots, FUZZYNAV_ROBOTS), the operators
#       (FUZZYNAV_OPERATORS: operator, bound to every robot, and operator2, bound to the last
#       robot only) and intruder (authenticated, permitted nothing)
#   OUT/rogue/permissions_ca.pem, OUT/intruder/permissions_rogue.p7s
#       a CA nobody trusts and "everything allowed" permissions signed by it, for the tests of
#       an intruder that signs its own permissions.
# Idempotent: keys and certificates are made once (all again when a CA key is missing); the
# XML documents are regenerated and re-signed on every run (cheap), so template edits apply.
# Environment: FUZZYNAV_TOPIC_PREFIX (default fuzzynav) is written into the permissions;
# FUZZYNAV_RTPS_PROTECTION (default SIGN) is the governance's rtps_protection_kind;
# FUZZYNAV_ROBOTS (default "robot1 robot2") names the robot identities;
# FUZZYNAV_OPERATORS (default "operator=robot1,robot2 operator2=robot2": every robot, and the
# last one) names the operator identities, each with the robots it is bound to;
# FUZZYNAV_BIND_ROBOTS (default 1) grants each robot its own DDS partition only, each operator
# the partitions of its robots only (goals, status, and reading their data) and the daemon
# every partition; 0 writes the topic-level permissions that dds.security.bind_robots: false
# needs (every operator then reaches every robot); FUZZYNAV_PKI_TEMPLATES names the folder of
# governance.xml, permissions.xml.in and rules/ (default: config/security of this source tree,
# else the installed copy).
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
# Templates: the source tree (deploy/pki/../../config/security), then an installed layout
# (/usr/share/fuzzynav/pki/ beside /usr/share/fuzzynav/security/), then the system paths.
find_templates() {
  local d
  for d in ${FUZZYNAV_PKI_TEMPLATES:-} "$here/../../config/security" "$here/../security" \
    /usr/share/fuzzynav/security /etc/fuzzynav/security; do
    if [[ -f $d/permissions.xml.in && -f $d/governance.xml && -d $d/rules ]]; then
      (cd "$d" && pwd)
      return 0
    fi
  done
  echo "make-dev-pki.sh: no templates (governance.xml, permissions.xml.in, rules/) found;" \
    "set FUZZYNAV_PKI_TEMPLATES" >&2
  return 66
}
templates=$(find_templates) || exit 66
if [[ -f $here/../../CMakeLists.txt && $templates == "$(cd "$here/../.." && pwd)/config/security" ]]; then
  out=${1:-$(cd "$here/../.." && pwd)/build/pki}
else
  out=${1:-$PWD/pki}
fi
prefix=${FUZZYNAV_TOPIC_PREFIX:-fuzzynav}
rtps_protection=${FUZZYNAV_RTPS_PROTECTION:-SIGN}
robots=${FUZZYNAV_ROBOTS:-robot1 robot2}
bind_robots=${FUZZYNAV_BIND_ROBOTS:-1}
last_robot=${robots##* }
operators=${FUZZYNAV_OPERATORS:-operator=$(echo $robots | tr ' ' ',') operator2=$last_robot}
# Robot ids name DDS partitions and identities name folders: no wildcards (and nothing a shell
# or XML would mangle).
check_name() { # what name
  case $2 in
    *[!A-Za-z0-9_.-]* | '') echo "make-dev-pki.sh: bad $1 '$2' (letters, digits, _ . - only)" >&2; exit 64 ;;
  esac
}
for robot in $robots; do check_name "robot id" "$robot"; done
declare -A operator_robots # operator identity -> its robots, space-separated
for entry in $operators; do
  name=${entry%%=*} list=${entry#*=}
  if [[ $entry != *=* || -z ${list//,/} ]]; then
    echo "make-dev-pki.sh: FUZZYNAV_OPERATORS: '$entry' is not NAME=ROBOT[,ROBOT...]" >&2
    exit 64
  fi
  check_name "operator identity" "$name"
  case " fuzzynavd intruder rogue $robots " in
    *" $name "*) echo "make-dev-pki.sh: FUZZYNAV_OPERATORS: the name '$name' is taken" >&2; exit 64 ;;
  esac
  for robot in ${list//,/ }; do check_name "robot id (operator $name)" "$robot"; done
  operator_robots[$name]=${list//,/ }
done
days=3650
org="/C=DE/O=fuzzynav"

command -v openssl >/dev/null || { echo "make-dev-pki.sh: openssl is not installed" >&2; exit 69; }
mkdir -p "$out"
umask 077 # private keys readable by their owner only
# Write to a temporary file, then rename: a concurrent reader never sees half a file.
install_atomic() { mv -f "$1.tmp" "$1"; }

new_key() { openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1.tmp" 2>/dev/null && install_atomic "$1"; }

# CA: self-signed, ECDSA P-256 / SHA-256 (both DDS stacks accept it).
make_ca() { # dir name common-name
  local key=$1/$2.key cert=$1/$2.pem
  if [[ -f $key && -f $cert ]]; then return 1; fi
  mkdir -p "$1"
  new_key "$key"
  openssl req -x509 -new -key "$key" -sha256 -days "$days" -subj "$org/CN=$3" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" \
    -out "$cert.tmp" && install_atomic "$cert"
  return 0
}

make_identity() { # name
  local dir=$out/$1
  mkdir -p "$dir"
  if [[ -f $dir/key.pem && -f $dir/cert.pem && $fresh_ca -eq 0 ]]; then return; fi
  new_key "$dir/key.pem"
  openssl req -new -key "$dir/key.pem" -subj "$org/CN=$1" -out "$dir/req.csr"
  printf 'basicConstraints=CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' >"$dir/ext.cnf"
  openssl x509 -req -in "$dir/req.csr" -CA "$out/identity_ca.pem" -CAkey "$out/identity_ca.key" \
    -set_serial "0x$(openssl rand -hex 8)" -days "$days" -sha256 -extfile "$dir/ext.cnf" \
    -out "$dir/cert.pem.tmp" 2>/dev/null && install_atomic "$dir/cert.pem"
  rm -f "$dir/req.csr" "$dir/ext.cnf"
}

# S/MIME clear-signed, as the builtin Access-Permissions plugins of Fast DDS and Cyclone DDS read it.
sign() { # in.xml out.p7s ca-dir ca-name
  openssl smime -sign -text -in "$1" -out "$2.tmp" -signer "$3/$4.pem" -inkey "$3/$4.key" &&
    install_atomic "$2"
}

# Permissions of `name` from the role's rules (config/security/rules/<role>.xml).
# With the binding, a robot's rules name its own partition, an operator's the partitions of its
# robots and the daemon's every partition ("*"); without it, no partition element: the default
# partition only, as the transport uses.
partitions_of() { # name role
  if [[ $bind_robots != 1 ]]; then return; fi
  local robot parts=
  case $2 in
    robot) parts="<partition>$1</partition>" ;;
    operator) for robot in ${operator_robots[$1]}; do parts+="<partition>$robot</partition>"; done ;;
    daemon) parts="<partition>*</partition>" ;;
  esac
  if [[ -n $parts ]]; then printf '          <partitions>%s</partitions>' "$parts"; fi
}

make_permissions() { # name role out.xml
  local subject not_before not_after rules parts
  # RFC 2253 order (CN first): what Fast DDS compares against; Cyclone DDS ignores the order.
  subject=$(openssl x509 -in "$out/$1/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')
  not_before=$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)
  not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)
  parts=$(partitions_of "$1" "$2")
  rules=$(sed -e "s|@PREFIX@|$prefix|g" -e "s|@ROBOT_PARTITIONS@|$parts|g" -e "s|@NAME@|$1|g" \
    "$templates/rules/$2.xml")
  awk -v name="$1" -v role="$2" -v subject="$subject" -v nb="$not_before" -v na="$not_after" \
    -v rules="$rules" '{
      gsub(/@NAME@/, name); gsub(/@ROLE@/, role); gsub(/@SUBJECT@/, subject)
      gsub(/@NOT_BEFORE@/, nb); gsub(/@NOT_AFTER@/, na)
      if ($0 == "@RULES@") print rules; else print
    }' "$templates/permissions.xml.in" >"$3"
}

fresh_ca=0
if make_ca "$out" identity_ca "fuzzynav dev identity CA"; then fresh_ca=1; fi
make_ca "$out" permissions_ca "fuzzynav dev permissions CA" || true
make_ca "$out/rogue" permissions_ca "rogue permissions CA" || true

sed "s|@RTPS_PROTECTION@|$rtps_protection|" "$templates/governance.xml" >"$out/governance.xml"
sign "$out/governance.xml" "$out/governance.p7s" "$out" permissions_ca
# The rogue intruder trusts its own CA, so it needs a governance signed by it too.
sign "$out/governance.xml" "$out/rogue/governance.p7s" "$out/rogue" permissions_ca

entries="fuzzynavd:daemon intruder:none"
for robot in $robots; do entries+=" $robot:robot"; done
for name in "${!operator_robots[@]}"; do entries+=" $name:operator"; done
for entry in $entries; do
  name=${entry%%:*} role=${entry##*:}
  make_identity "$name"
  make_permissions "$name" "$role" "$out/$name/permissions.xml"
  sign "$out/$name/permissions.xml" "$out/$name/permissions.p7s" "$out" permissions_ca
done
make_permissions intruder all "$out/intruder/permissions_rogue.xml"
sign "$out/intruder/permissions_rogue.xml" "$out/intruder/permissions_rogue.p7s" "$out/rogue" permissions_ca

# Certificates and signed documents are public; the private keys stay 0600.
find "$out" \( -name '*.pem' ! -name key.pem -o -name '*.p7s' -o -name '*.xml' \) -exec chmod 0644 {} +
echo "make-dev-pki.sh: development PKI in $out"
