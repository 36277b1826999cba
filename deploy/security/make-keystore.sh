#!/usr/bin/env bash
# The keys and policies of a secure beatsync deployment (DDS-Security: PKI-DH authentication,
# Access-Permissions, AES-GCM-GMAC), made with openssl.
#
#   make-keystore.sh init DIR [--rtps KIND] [--command KIND] [--frames KIND] [--others KIND] [--days N]
#       two certificate authorities (identities, permissions), the signed governance, an empty
#       revocation list and one identity for every node of the manifests in deploy/manifests/;
#       --rtps KIND (NONE, SIGN or ENCRYPT; default ENCRYPT) protects every message between two
#       participants; --command, --frames and --others KIND (default NONE) add per-endpoint
#       submessage protection to the command path, us/frame and the other topics
#   make-keystore.sh node DIR NAME [--publish "TOPIC ..."] [--days N] [--expired]
#       one more identity (a site's own bridge, a test's); NAME's topics are those below unless
#       --publish names them; --expired makes a certificate that ended in 2020
#   make-keystore.sh revoke DIR NAME
#       revokes NAME's certificate and rewrites the revocation list that every node reads at start
#
# The keystore:
#   DIR/identity_ca.pem, permissions_ca.pem    the two authorities' certificates (public)
#   DIR/governance.p7s                         who may join and how messages are protected, signed
#   DIR/crl.pem                                the identity authority's revocation list
#   DIR/nodes/NAME/{cert,key}.pem              a node's identity (its key readable by the node only)
#   DIR/nodes/NAME/permissions.p7s             what it may publish, signed by the permissions CA
#   DIR/nodes/NAME/security.xml                its Fast DDS participant profile "security:NAME"
#   DIR/private/                               the authorities' keys and database: keep these
#                                              off the carts (a site signs on an offline machine)
#
# A node joins securely with --security DIR (or BEATSYNC_SECURITY_DIR=DIR): it reads its own
# DIR/nodes/NAME/security.xml. Identities and permissions have separate authorities, so that
# a node's certificate cannot sign permissions of its own.
set -euo pipefail

die() { echo "make-keystore.sh: $*" >&2; exit 1; }

# What each node may publish, besides health and the clock exchange that every node writes.
# The node names are those of deploy/manifests/*.yaml; the topics those of docs/topics.md.
COMMON_TOPICS="health clock/request clock/reply"
topics_of() {
  case "$1" in
    simulator) echo "us/frame us/poi ecg/samples sim/truth" ;;
    imaging) echo "us/poi" ;;
    ecg-detector) echo "ecg/wave" ;;
    motion-predictor) echo "motion/predicted" ;;
    controller-primary | controller-backup) echo "robot/command haptic/feedback" ;;
    haptic-master) echo "surgeon/command" ;;
    robot) echo "robot/state" ;;
    safety-monitor) echo "safety/mode heart/state security/event" ;;
    recorder | console) echo "" ;;
    ping-pub | ping-sub | ping-echo | ping-pingpong) echo "ping ping/echo" ;;
    *) return 1 ;;
  esac
}
DEFAULT_NODES="simulator imaging ecg-detector motion-predictor controller-primary controller-backup
  haptic-master robot safety-monitor recorder console ping-pub ping-sub ping-echo ping-pingpong"

# The topics only their owners may write, encrypted and signed; every other topic is signed.
PROTECTED_TOPICS="robot/command safety/mode surgeon/command"

ca_config() {  # the identity CA's openssl ca configuration
  local dir="$1"
  cat <<EOF
[ ca ]
default_ca = identity_ca
[ identity_ca ]
dir = $dir/private/identity_ca
database = \$dir/index.txt
serial = \$dir/serial
crlnumber = \$dir/crlnumber
new_certs_dir = \$dir/certs
certificate = $dir/identity_ca.pem
private_key = \$dir/key.pem
default_md = sha256
default_crl_days = 3650
policy = any_name
unique_subject = no
copy_extensions = none
[ any_name ]
commonName = supplied
organizationName = optional
EOF
}

sign_document() {  # sign_document DIR IN OUT: S/MIME signature by the permissions CA
  openssl smime -sign -text -in "$2" -out "$3" \
    -signer "$1/permissions_ca.pem" -inkey "$1/private/permissions_ca/key.pem" 2>/dev/null ||
    die "could not sign $2"
}

write_governance() {  # write_governance DIR FRAMES_KIND OTHERS_KIND COMMAND_KIND RTPS_KIND
  local dir="$1" frames="$2" others="$3" command="$4" rtps="$5" rules="" t
  # Every RTPS message between two participants is encrypted and authenticated with the keys
  # of that pair (rtps_protection_kind, --rtps ENCRYPT by default): the command path and all else.
  # Per-endpoint submessage protection (metadata_protection_kind, here NONE unless asked for)
  # lost every sample of a writer to its readers for whole runs in 1 of 5 runs on this host
  # with Fast DDS 2.9.1, and payload protection (data_protection_kind) failed to decode most
  # samples; docs/results.md, "Security". Access control applies to every topic either way.
  for t in $PROTECTED_TOPICS; do
    rules+="$(topic_rule "$t" "$command" NONE)"$'\n'
  done
  rules+="$(topic_rule us/frame "$frames" NONE)"$'\n'
  rules+="$(topic_rule '*' "$others" NONE)"
  cat >"$dir/governance.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- beatsync's governance: made by deploy/security/make-keystore.sh; change it there. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>$rtps</rtps_protection_kind>
      <topic_access_rules>
$rules
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
  sign_document "$dir" "$dir/governance.xml" "$dir/governance.p7s"
}

topic_rule() {  # topic_rule EXPRESSION METADATA_KIND DATA_KIND
  cat <<EOF
        <topic_rule>
          <topic_expression>$1</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>$2</metadata_protection_kind>
          <data_protection_kind>$3</data_protection_kind>
        </topic_rule>
EOF
}

write_permissions() {  # write_permissions DIR NAME "TOPIC ..." NOT_AFTER
  local dir="$1" name="$2" publish="$3" not_after="$4" topics="" t
  for t in $publish $COMMON_TOPICS; do topics+="            <topic>$t</topic>"$'\n'; done
  cat >"$dir/nodes/$name/permissions.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>CN=$name</subject_name>
      <validity><not_before>2020-01-01T00:00:00</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
        <publish>
          <topics>
$topics          </topics>
        </publish>
        <subscribe>
          <topics><topic>*</topic></topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  sign_document "$dir" "$dir/nodes/$name/permissions.xml" "$dir/nodes/$name/permissions.p7s"
}

write_participant_profile() {  # write_participant_profile DIR NAME
  local dir="$1" name="$2" uri="file://$1"
  cat >"$dir/nodes/$name/security.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- $name's DDS-Security properties (deploy/security/make-keystore.sh). A node started with
     --security $dir adds them to the participant its --dds-profile describes. -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="security:$name">
    <rtps>
      <propertiesPolicy>
        <properties>
          <property><name>dds.sec.auth.plugin</name><value>builtin.PKI-DH</value></property>
          <property><name>dds.sec.auth.builtin.PKI-DH.identity_ca</name><value>$uri/identity_ca.pem</value></property>
          <property><name>dds.sec.auth.builtin.PKI-DH.identity_certificate</name><value>$uri/nodes/$name/cert.pem</value></property>
          <property><name>dds.sec.auth.builtin.PKI-DH.identity_crl</name><value>$uri/crl.pem</value></property>
          <property><name>dds.sec.auth.builtin.PKI-DH.private_key</name><value>$uri/nodes/$name/key.pem</value></property>
          <property><name>dds.sec.access.plugin</name><value>builtin.Access-Permissions</value></property>
          <property><name>dds.sec.access.builtin.Access-Permissions.permissions_ca</name><value>$uri/permissions_ca.pem</value></property>
          <property><name>dds.sec.access.builtin.Access-Permissions.governance</name><value>$uri/governance.p7s</value></property>
          <property><name>dds.sec.access.builtin.Access-Permissions.permissions</name><value>$uri/nodes/$name/permissions.p7s</value></property>
          <property><name>dds.sec.crypto.plugin</name><value>builtin.AES-GCM-GMAC</value></property>
        </properties>
      </propertiesPolicy>
    </rtps>
  </participant>
</profiles>
EOF
}

make_ca() {  # make_ca DIR WHICH SUBJECT DAYS
  local dir="$1" which="$2"
  mkdir -p "$dir/private/$which/certs"
  openssl ecparam -name prime256v1 -genkey -noout -out "$dir/private/$which/key.pem"
  openssl req -x509 -new -sha256 -key "$dir/private/$which/key.pem" -subj "$3" -days "$4" \
    -out "$dir/$which.pem" 2>/dev/null || die "could not make the $which certificate"
}

make_node() {  # make_node DIR NAME "TOPIC ..." DAYS EXPIRED(0|1)
  local dir="$1" name="$2" publish="$3" days="$4" expired="$5"
  [[ "$name" =~ ^[A-Za-z0-9][A-Za-z0-9._-]*$ ]] || die "node name '$name' is not [A-Za-z0-9._-]"
  [ -f "$dir/private/identity_ca/key.pem" ] || die "'$dir' is not a keystore (run: make-keystore.sh init $dir)"
  local node_dir="$dir/nodes/$name"
  mkdir -p "$node_dir"
  (umask 077 && openssl ecparam -name prime256v1 -genkey -noout -out "$node_dir/key.pem")
  openssl req -new -sha256 -key "$node_dir/key.pem" -subj "/CN=$name" -out "$node_dir/request.csr" 2>/dev/null
  local dates=(-days "$days")
  [ "$expired" = 1 ] && dates=(-startdate 20200101000000Z -enddate 20200102000000Z)
  ca_config "$dir" >"$dir/private/identity_ca/openssl.cnf"
  openssl ca -batch -notext -config "$dir/private/identity_ca/openssl.cnf" "${dates[@]}" \
    -in "$node_dir/request.csr" -out "$node_dir/cert.pem" 2>"$dir/private/last-error.txt" ||
    die "could not sign $name's certificate: $(cat "$dir/private/last-error.txt")"
  rm -f "$node_dir/request.csr"
  local not_after
  not_after="$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)"
  write_permissions "$dir" "$name" "$publish" "$not_after"
  write_participant_profile "$dir" "$name"
}

write_crl() {
  openssl ca -gencrl -config "$1/private/identity_ca/openssl.cnf" -out "$1/crl.pem" 2>/dev/null ||
    die "could not write the revocation list"
}

command -v openssl >/dev/null || die "openssl is not installed (scripts/install-deps.sh installs it)"
[ $# -ge 2 ] || die "usage: make-keystore.sh init DIR [--rtps KIND] [--command KIND] [--frames KIND] [--others KIND] [--days N] | node DIR NAME [--publish \"TOPIC ...\"] [--days N] [--expired] | revoke DIR NAME"
cmd="$1"
dir="$2"
shift 2
case "$cmd" in
  init)
    frames=NONE others=NONE command=NONE rtps=ENCRYPT days=3650
    while [ $# -gt 0 ]; do
      case "$1" in
        --frames) frames="${2:-}"; shift 2 ;;
        --others) others="${2:-}"; shift 2 ;;
        --command) command="${2:-}"; shift 2 ;;
        --rtps) rtps="${2:-}"; shift 2 ;;
        --days) days="${2:-}"; shift 2 ;;
        *) die "init: unknown option '$1'" ;;
      esac
    done
    [[ "$frames" =~ ^(SIGN|ENCRYPT|NONE)$ ]] || die "--frames '$frames' is not SIGN, ENCRYPT or NONE"
    for kind in "$frames" "$others" "$command" "$rtps"; do
      [[ "$kind" =~ ^(SIGN|ENCRYPT|NONE)$ ]] || die "protection kind '$kind' is not NONE, SIGN or ENCRYPT"
    done
    [[ "$days" =~ ^[0-9]+$ ]] || die "--days '$days' is not a number of days"
    [ ! -e "$dir/private" ] || die "'$dir' already holds a keystore (remove it to start again)"
    mkdir -p "$dir/nodes"
    dir="$(cd "$dir" && pwd)"
    chmod 700 "$dir"
    mkdir -p "$dir/private" && chmod 700 "$dir/private"
    make_ca "$dir" identity_ca "/CN=beatsync identity CA" "$days"
    make_ca "$dir" permissions_ca "/CN=beatsync permissions CA" "$days"
    : >"$dir/private/identity_ca/index.txt"
    echo 1000 >"$dir/private/identity_ca/serial"
    echo 1000 >"$dir/private/identity_ca/crlnumber"
    ca_config "$dir" >"$dir/private/identity_ca/openssl.cnf"
    write_governance "$dir" "$frames" "$others" "$command" "$rtps"
    write_crl "$dir"
    for n in $DEFAULT_NODES; do make_node "$dir" "$n" "$(topics_of "$n")" "$days" 0; done
    echo "make-keystore.sh: keystore in $dir (messages $rtps; submessages: command path $command, us/frame $frames, other topics $others; nodes: $(echo $DEFAULT_NODES))"
    ;;
  node)
    [ $# -ge 1 ] || die "node: which node? (make-keystore.sh node DIR NAME)"
    name="$1"
    shift
    publish="" have_publish=0 days=3650 expired=0
    while [ $# -gt 0 ]; do
      case "$1" in
        --publish) publish="${2:-}"; have_publish=1; shift 2 ;;
        --days) days="${2:-}"; shift 2 ;;
        --expired) expired=1; shift ;;
        *) die "node: unknown option '$1'" ;;
      esac
    done
    [[ "$days" =~ ^[0-9]+$ ]] || die "--days '$days' is not a number of days"
    if [ "$have_publish" = 0 ]; then
      publish="$(topics_of "$name")" || die "node '$name' is not one of the manifests' nodes: say what it publishes with --publish \"TOPIC ...\""
    fi
    dir="$(cd "$dir" && pwd)"
    make_node "$dir" "$name" "$publish" "$days" "$expired"
    echo "make-keystore.sh: identity $name in $dir/nodes/$name"
    ;;
  revoke)
    [ $# -eq 1 ] || die "revoke: which node? (make-keystore.sh revoke DIR NAME)"
    dir="$(cd "$dir" && pwd)"
    [ -f "$dir/nodes/$1/cert.pem" ] || die "no identity '$1' in $dir/nodes"
    openssl ca -revoke "$dir/nodes/$1/cert.pem" -config "$dir/private/identity_ca/openssl.cnf" 2>"$dir/private/last-error.txt" ||
      die "could not revoke $1: $(cat "$dir/private/last-error.txt")"
    write_crl "$dir"
    echo "make-keystore.sh: $1 revoked; nodes started from now on refuse it"
    ;;
  *) die "unknown command '$cmd' (init, node or revoke)" ;;
esac
