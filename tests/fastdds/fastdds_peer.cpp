// A second DDS vendor on Tandem's wire: eProsima Fast DDS (Debian's libfastrtps 2.9, ROS 2's
// default middleware) with its own type definitions of the ROS 2 messages, written here by hand
// from the ROS 2 .msg layouts (no Tandem code, no generated code): TopicDataTypes named as
// ROS 2's RMW names them, serialised as plain XCDR1 little-endian CDR with Fast CDR.
//
//   fastdds_peer sub joint_states|wrench --domain D [--count N] [--timeout S]
//       prints each sample received on rt/joint_states or rt/ft_sensor/wrench as one JSON line
//   fastdds_peer pub joint_states --domain D [--count N] [--rate HZ] [--timeout S]
//       publishes sample k = 0, 1, ... of known values (see joint_state_sample) on rt/joint_states
//
// Transport: UDPv4 on 127.0.0.1 only (no shared memory, so it really talks to the other
// vendor), 127.0.0.1 as initial peer (Cyclone's loopback configuration has no multicast).
// Exit 0 when --count samples were received / published to a matched reader, 1 otherwise.
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#if defined(__SANITIZE_ADDRESS__)
// Under make test-sanitize: Fast DDS 2.9 itself (Debian's libfastrtps, not instrumented) deletes
// a DataReader's StatisticsReaderImpl (allocated as 64 bytes) through ~RTPSReader as a 56-byte
// object, which ASan's sized operator delete reports as new-delete-type-mismatch at every
// delete_datareader (DdsInterop.FastDdsDecodesTandemsJointStatesAndWrenches and
// .TandemRunDdsReachesAFastDdsReader failed with it). The defect is in the library, not in this
// peer; only that one check is off, the rest of ASan (and ASAN_OPTIONS) still applies here.
extern "C" __attribute__((visibility("default"), used)) const char* __asan_default_options() {
  return "new_delete_type_mismatch=0";
}
#endif

using namespace eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::InstanceHandle_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;

namespace {

// ---------------------------------------------------------------- the ROS 2 messages
struct Time {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
};
struct Header {
  Time stamp;
  std::string frame_id;
};
struct JointState {  // sensor_msgs/msg/JointState
  Header header;
  std::vector<std::string> name;
  std::vector<double> position, velocity, effort;
};
struct WrenchStamped {  // geometry_msgs/msg/WrenchStamped
  Header header;
  double force[3] = {0, 0, 0};
  double torque[3] = {0, 0, 0};
};

void put(eprosima::fastcdr::Cdr& c, const Header& h) {
  c << h.stamp.sec << h.stamp.nanosec << h.frame_id;
}
void get(eprosima::fastcdr::Cdr& c, Header& h) {
  c >> h.stamp.sec >> h.stamp.nanosec >> h.frame_id;
}
void put(eprosima::fastcdr::Cdr& c, const JointState& m) {
  put(c, m.header);
  c << m.name << m.position << m.velocity << m.effort;
}
void get(eprosima::fastcdr::Cdr& c, JointState& m) {
  get(c, m.header);
  c >> m.name >> m.position >> m.velocity >> m.effort;
}
void put(eprosima::fastcdr::Cdr& c, const WrenchStamped& m) {
  put(c, m.header);
  for (double v : m.force) c << v;
  for (double v : m.torque) c << v;
}
void get(eprosima::fastcdr::Cdr& c, WrenchStamped& m) {
  get(c, m.header);
  for (double& v : m.force) c >> v;
  for (double& v : m.torque) c >> v;
}

// One TopicDataType per message: plain CDR (encapsulation CDR_LE, XCDR1), no key.
template <class T>
class RosType : public TopicDataType {
 public:
  explicit RosType(const char* dds_name) {
    setName(dds_name);
    m_typeSize = 8192;  // bound of one serialised sample (payload pool); ours are far smaller
    m_isGetKeyDefined = false;
    auto_fill_type_object(false);
    auto_fill_type_information(false);
  }
  bool serialize(void* data, SerializedPayload_t* payload) override {
    eprosima::fastcdr::FastBuffer buf(reinterpret_cast<char*>(payload->data), payload->max_size);
    eprosima::fastcdr::Cdr ser(buf, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS,
                               eprosima::fastcdr::Cdr::DDS_CDR);
    payload->encapsulation = CDR_LE;
    try {
      ser.serialize_encapsulation();
      put(ser, *static_cast<T*>(data));
    } catch (const std::exception&) {
      return false;
    }
    payload->length = static_cast<std::uint32_t>(ser.getSerializedDataLength());
    return true;
  }
  bool deserialize(SerializedPayload_t* payload, void* data) override {
    eprosima::fastcdr::FastBuffer buf(reinterpret_cast<char*>(payload->data), payload->length);
    eprosima::fastcdr::Cdr deser(buf, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                                 eprosima::fastcdr::Cdr::DDS_CDR);
    try {
      deser.read_encapsulation();
      get(deser, *static_cast<T*>(data));
    } catch (const std::exception&) {
      return false;
    }
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return [this, data] {
      SerializedPayload_t p(m_typeSize);
      return serialize(data, &p) ? p.length : m_typeSize;
    };
  }
  void* createData() override { return new T(); }
  void deleteData(void* data) override { delete static_cast<T*>(data); }
  bool getKey(void*, InstanceHandle_t*, bool) override { return false; }
};

// ---------------------------------------------------------------- output
void print_doubles(const double* v, std::size_t n) {
  std::printf("[");
  for (std::size_t i = 0; i < n; ++i) std::printf("%s%.17g", i ? "," : "", v[i]);
  std::printf("]");
}
void print_header(const Header& h) {
  std::printf("{\"header\":{\"stamp\":{\"sec\":%" PRId32 ",\"nanosec\":%" PRIu32
              "},\"frame_id\":\"%s\"}",
              h.stamp.sec, h.stamp.nanosec, h.frame_id.c_str());
}
void print(const JointState& m) {
  print_header(m.header);
  std::printf(",\"name\":[");
  for (std::size_t i = 0; i < m.name.size(); ++i)
    std::printf("%s\"%s\"", i ? "," : "", m.name[i].c_str());
  std::printf("],\"position\":");
  print_doubles(m.position.data(), m.position.size());
  std::printf(",\"velocity\":");
  print_doubles(m.velocity.data(), m.velocity.size());
  std::printf(",\"effort\":");
  print_doubles(m.effort.data(), m.effort.size());
  std::printf("}\n");
  std::fflush(stdout);
}
void print(const WrenchStamped& m) {
  print_header(m.header);
  std::printf(",\"force\":");
  print_doubles(m.force, 3);
  std::printf(",\"torque\":");
  print_doubles(m.torque, 3);
  std::printf("}\n");
  std::fflush(stdout);
}

/// Sample k of the publisher: values a test can recompute exactly.
JointState joint_state_sample(int k) {
  JointState m;
  m.header.stamp = {k, static_cast<std::uint32_t>(1000 * k)};
  m.header.frame_id = "fastdds";
  for (int i = 0; i < 6; ++i) {
    m.name.push_back("joint_" + std::to_string(i + 1));
    m.position.push_back(0.1 * i + 0.001 * k);
    m.velocity.push_back(-0.5 * i);
    m.effort.push_back(1.5 * i + 0.25 * k);
  }
  return m;
}

// ---------------------------------------------------------------- DDS
DomainParticipant* make_participant(int domain) {
  DomainParticipantQos qos;
  qos.name("tandem_fastdds_peer");
  qos.transport().use_builtin_transports = false;  // no shared memory: real UDP to the other vendor
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.push_back("127.0.0.1");
  qos.transport().user_transports.push_back(udp);
  eprosima::fastrtps::rtps::Locator_t peer;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, 127, 0, 0, 1);
  peer.port = 0;  // 0: the discovery ports of participant ids 0.. on that address
  qos.wire_protocol().builtin.initialPeersList.push_back(peer);
  qos.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod = {0, 200'000'000};
  return DomainParticipantFactory::get_instance()->create_participant(
      static_cast<DomainId_t>(domain), qos);
}

struct Args {
  std::string mode, what;
  int domain = 0;
  long count = 10;
  double rate = 100.0;
  double timeout = 20.0;
};

bool parse(int argc, char** argv, Args& a) {
  if (argc < 3) return false;
  a.mode = argv[1];
  a.what = argv[2];
  for (int i = 3; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    const char* v = argv[i + 1];
    if (k == "--domain")
      a.domain = std::atoi(v);
    else if (k == "--count")
      a.count = std::atol(v);
    else if (k == "--rate")
      a.rate = std::atof(v);
    else if (k == "--timeout")
      a.timeout = std::atof(v);
    else
      return false;
  }
  return (a.mode == "sub" && (a.what == "joint_states" || a.what == "wrench")) ||
         (a.mode == "pub" && a.what == "joint_states");
}

template <class T>
int subscribe(DomainParticipant* p, const char* type_name, const char* topic_name, const Args& a) {
  TypeSupport type(new RosType<T>(type_name));
  type.register_type(p);
  Topic* topic = p->create_topic(topic_name, type_name, TOPIC_QOS_DEFAULT);
  Subscriber* sub = p->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
  DataReaderQos rq = DATAREADER_QOS_DEFAULT;
  rq.reliability().kind = BEST_EFFORT_RELIABILITY_QOS;  // matches Tandem's best-effort state topics
  rq.history().kind = KEEP_LAST_HISTORY_QOS;
  rq.history().depth = 100;
  rq.data_sharing().off();
  DataReader* reader = sub->create_datareader(topic, rq);
  if (reader == nullptr) return 1;
  long received = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(a.timeout);
  while (received < a.count && std::chrono::steady_clock::now() < end) {
    reader->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 100'000'000));
    T sample;
    SampleInfo info;
    while (received < a.count &&
           reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      print(sample);
      ++received;
    }
  }
  std::fprintf(stderr, "fastdds_peer: %ld of %ld samples of %s\n", received, a.count, topic_name);
  sub->delete_datareader(reader);
  p->delete_subscriber(sub);
  p->delete_topic(topic);
  return received >= a.count ? 0 : 1;
}

int publish(DomainParticipant* p, const Args& a) {
  const char* type_name = "sensor_msgs::msg::dds_::JointState_";
  TypeSupport type(new RosType<JointState>(type_name));
  type.register_type(p);
  Topic* topic = p->create_topic("rt/joint_states", type_name, TOPIC_QOS_DEFAULT);
  Publisher* pub = p->create_publisher(PUBLISHER_QOS_DEFAULT);
  DataWriterQos wq = DATAWRITER_QOS_DEFAULT;
  wq.reliability().kind = RELIABLE_RELIABILITY_QOS;  // what a ROS 2 publisher asks by default
  wq.durability().kind = VOLATILE_DURABILITY_QOS;
  wq.history().kind = KEEP_LAST_HISTORY_QOS;
  wq.history().depth = 100;
  wq.data_sharing().off();
  DataWriter* writer = pub->create_datawriter(topic, wq);
  if (writer == nullptr) return 1;
  // Publish only once a reader has matched, so the count means samples offered to it.
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(a.timeout);
  PublicationMatchedStatus st;
  for (;;) {
    writer->get_publication_matched_status(st);
    if (st.current_count > 0) break;
    if (std::chrono::steady_clock::now() > end) {
      std::fprintf(stderr, "fastdds_peer: no reader of rt/joint_states matched within %g s\n",
                   a.timeout);
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // Give the reader's side its own match of us (discovery is symmetric but not simultaneous).
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const auto period = std::chrono::duration<double>(1.0 / a.rate);
  for (long k = 0; k < a.count; ++k) {
    JointState m = joint_state_sample(static_cast<int>(k));
    writer->write(&m);
    std::this_thread::sleep_for(period);
  }
  writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
  std::fprintf(stderr, "fastdds_peer: published %ld samples on rt/joint_states\n", a.count);
  pub->delete_datawriter(writer);
  p->delete_publisher(pub);
  p->delete_topic(topic);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  if (!parse(argc, argv, a)) {
    std::fprintf(
        stderr,
        "usage: fastdds_peer sub joint_states|wrench --domain D [--count N] [--timeout S]\n"
        "       fastdds_peer pub joint_states --domain D [--count N] [--rate HZ] [--timeout S]\n");
    return 2;
  }
  DomainParticipant* p = make_participant(a.domain);
  if (p == nullptr) {
    std::fprintf(stderr, "fastdds_peer: no participant on domain %d\n", a.domain);
    return 1;
  }
  int rc = 1;
  if (a.mode == "sub" && a.what == "joint_states")
    rc = subscribe<JointState>(p, "sensor_msgs::msg::dds_::JointState_", "rt/joint_states", a);
  else if (a.mode == "sub")
    rc = subscribe<WrenchStamped>(p, "geometry_msgs::msg::dds_::WrenchStamped_",
                                  "rt/ft_sensor/wrench", a);
  else
    rc = publish(p, a);
  DomainParticipantFactory::get_instance()->delete_participant(p);
  return rc;
}
