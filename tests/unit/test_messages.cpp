/// @file test_messages.cpp
/// What goes on the wire, checked without a network: every message's field
/// list (messages.hpp) names every member of its struct once, with the names
/// and in the order of idl/resbed.idl, so the backends' converters, which
/// walk these lists, miss no field; the pair walk reaches data members and
/// fastddsgen-style accessors alike; the tests' message comparison names the
/// field that differs; and the topic table has one row per topic with the
/// QoS of topic_qos().
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <typeinfo>
#include <utility>
#include <vector>

#include "resbed/errors.hpp"
#include "resbed/message_fields.hpp"
#include "resbed/messages.hpp"
#include "resbed/qos.hpp"
#include "resbed/topic_table.hpp"
#include "tests/support/message_equality.hpp"

namespace resbed {
namespace {

// ---------------------------------------------------------------------------
// How many members an aggregate has: the largest N for which T{x1, ..., xN}
// compiles with initialisers that convert to anything.

struct AnyMember {
  template <class T>
  operator T() const;  // NOLINT(google-explicit-constructor): only in unevaluated brace-initialisation
};
template <class T, class... Init>
concept BraceInitialisable = requires { T{std::declval<Init>()...}; };
template <class T, std::size_t... I>
constexpr bool initialisable_with(std::index_sequence<I...>) {
  return BraceInitialisable<T, decltype((void)I, AnyMember{})...>;
}
template <class T, std::size_t N = 0>
constexpr std::size_t member_count() {
  if constexpr (!initialisable_with<T>(std::make_index_sequence<N + 1>{}))
    return N;
  else
    return member_count<T, N + 1>();
}

template <class Message>
std::vector<std::string> field_names() {
  std::vector<std::string> names;
  for_each_field(Message{}, [&](const auto& field) { names.emplace_back(field.name); });
  return names;
}

template <class Message>
void expect_every_member_listed_once() {
  SCOPED_TRACE(typeid(Message).name());
  const std::vector<std::string> names = field_names<Message>();
  EXPECT_EQ(names.size(), member_count<Message>()) << "the field list leaves out a member, or lists one twice";
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size()) << "a field listed twice";
  EXPECT_EQ(field_count(Message{}), names.size());
}

TEST(MessageFields, EveryListNamesEveryMemberOfItsStructOnce) {
  expect_every_member_listed_once<Header>();
  expect_every_member_listed_once<Measurement>();
  expect_every_member_listed_once<AgentMessage>();
  expect_every_member_listed_once<Actuation>();
  expect_every_member_listed_once<StepCommand>();
  expect_every_member_listed_once<Progress>();
  expect_every_member_listed_once<StepFrame>();
  expect_every_member_listed_once<Ready>();
}

// ---------------------------------------------------------------------------
// The IDL's structs: name -> members (type, name) in order.

struct IdlMember {
  std::string type;
  std::string name;
};
using IdlStructs = std::map<std::string, std::vector<IdlMember>>;

IdlStructs read_idl(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << "cannot read " << path;
  std::stringstream text;
  text << in.rdbuf();
  const std::string source = std::regex_replace(text.str(), std::regex("//[^\n]*"), "");
  IdlStructs structs;
  const std::regex struct_re(R"(struct\s+(\w+)\s*\{([^}]*)\})");
  const std::regex member_re(R"(^\s*(.*\S)\s+(\w+)\s*$)");
  for (std::sregex_iterator it(source.begin(), source.end(), struct_re), end; it != end; ++it) {
    std::vector<IdlMember>& members = structs[(*it)[1]];
    std::stringstream body((*it)[2]);
    for (std::string declaration; std::getline(body, declaration, ';');) {
      std::smatch m;
      if (std::regex_match(declaration, m, member_re)) members.push_back({m[1], m[2]});
    }
  }
  return structs;
}

/// The field list of `message` against the IDL struct `idl_name`, and the
/// lists of its nested structs against the IDL's member types.
template <class Message>
void expect_matches_idl(const IdlStructs& idl, const std::string& idl_name) {
  SCOPED_TRACE("IDL struct " + idl_name);
  ASSERT_TRUE(idl.count(idl_name)) << "no struct " << idl_name << " in the IDL";
  const std::vector<IdlMember>& members = idl.at(idl_name);
  std::size_t i = 0;
  for_each_field(Message{}, [&](const auto& field) {
    using T = std::remove_cvref_t<decltype(field.value)>;
    if (i >= members.size()) {
      ADD_FAILURE() << "field " << field.name << " is not in the IDL";
      return;
    }
    const IdlMember& member = members[i++];
    EXPECT_EQ(field.name, member.name) << "field " << i - 1;
    if constexpr (HasMessageFields<T>) {
      expect_matches_idl<T>(idl, member.type);
    } else if constexpr (VectorOfMessages<T>) {
      std::smatch element;
      ASSERT_TRUE(std::regex_match(member.type, element, std::regex(R"(sequence<\s*(\w+)\s*>)"))) << member.type;
      expect_matches_idl<typename T::value_type>(idl, element[1]);
    }
  });
  EXPECT_EQ(i, members.size()) << "the IDL has members the field list does not name";
}

TEST(MessageFields, ListsHaveTheNamesAndOrderOfTheIdl) {
  const IdlStructs idl = read_idl(std::string(RESBED_SOURCE_DIR) + "/idl/resbed.idl");
  ASSERT_EQ(std::variant_size_v<AnyMessage>, 4u);
  expect_matches_idl<StepCommand>(idl, "StepCommand");
  expect_matches_idl<Progress>(idl, "Progress");
  expect_matches_idl<Ready>(idl, "Ready");
  expect_matches_idl<StepFrame>(idl, "StepFrame");
}

// ---------------------------------------------------------------------------
// The pair walk, on the two shapes the vendors generate.

/// Like a fastddsgen class: private members behind accessors.
class AccessorHeader {
 public:
  uint32_t& step() { return step_; }
  uint32_t step() const { return step_; }
  double& sim_time() { return sim_time_; }
  double sim_time() const { return sim_time_; }
  int32_t& sender() { return sender_; }
  int32_t sender() const { return sender_; }
  uint32_t& delivery_step() { return delivery_step_; }
  uint32_t delivery_step() const { return delivery_step_; }

 private:
  uint32_t step_ = 0;
  double sim_time_ = 0;
  int32_t sender_ = 0;
  uint32_t delivery_step_ = 0;
};

/// Like an idlc struct: plain data members.
struct MemberHeader {
  uint32_t step;
  double sim_time;
  int32_t sender;
  uint32_t delivery_step;
};

TEST(MessageFields, PairWalkReachesAccessorsAndDataMembersOfTheSameName) {
  const Header plain{7, 0.25, -1, 9};
  AccessorHeader by_accessor;
  MemberHeader by_member{};
  auto copy = [](const char*, const auto& from, auto& to) { to = from; };
  for_each_field_pair(plain, by_accessor, copy);
  for_each_field_pair(plain, by_member, copy);
  EXPECT_EQ(by_accessor.step(), 7u);
  EXPECT_EQ(by_accessor.sim_time(), 0.25);
  EXPECT_EQ(by_accessor.sender(), -1);
  EXPECT_EQ(by_accessor.delivery_step(), 9u);
  EXPECT_EQ(by_member.step, 7u);
  EXPECT_EQ(by_member.delivery_step, 9u);

  // And back, from a const wire object (whose accessors return values).
  Header back;
  const AccessorHeader& wire = by_accessor;
  std::vector<std::string> names;
  for_each_field_pair(back, wire, [&](const char* name, auto& to, const auto& from) {
    names.emplace_back(name);
    to = from;
  });
  test_support::expect_fields_equal(plain, back);
  EXPECT_EQ(names, (std::vector<std::string>{"step", "sim_time", "sender", "delivery_step"}));
}

// ---------------------------------------------------------------------------
// The comparison of the transport tests.

StepFrame sample_frame() {
  StepFrame f;
  f.header = Header{3, 0.003, 0, 3};
  f.receiver = node_id::kAttacker;
  f.measurements = {Measurement{Header{3, 0.003, 0, 3}, 1, 0, {1.0, 2.0}}};
  f.messages = {AgentMessage{Header{3, 0.003, 2, 4}, 1, AgentMessageKind::kAck, 2, {}}};
  f.actuations = {Actuation{Header{3, 0.003, 1, 4}, 0, {0.5}}};
  f.steps = 1;
  return f;
}

TEST(MessageEquality, NamesTheFieldThatDiffers) {
  const StepFrame a = sample_frame();
  test_support::expect_messages_equal(a, a);

  StepFrame more_steps = a;
  more_steps.steps = 4;
  EXPECT_NONFATAL_FAILURE(test_support::expect_messages_equal(a, more_steps), "steps");

  StepFrame other_kind = a;
  other_kind.messages[0].kind = AgentMessageKind::kEstimate;
  EXPECT_NONFATAL_FAILURE(test_support::expect_messages_equal(a, other_kind), "messages[0].kind");

  StepFrame negative_zero = a;
  negative_zero.measurements[0].values[0] = 0.0;
  StepFrame positive_zero = a;
  positive_zero.measurements[0].values[0] = -0.0;
  EXPECT_NONFATAL_FAILURE(test_support::expect_messages_equal(negative_zero, positive_zero), "measurements[0].values");

  const Progress p{Header{1, 0.001, 2, 1}, "waiting", 0};
  Progress q = p;
  q.header.sim_time = 0.002;
  EXPECT_NONFATAL_FAILURE(test_support::expect_messages_equal(p, q), "header.sim_time");
}

// ---------------------------------------------------------------------------
// The topic table.

TEST(TopicTable, OneRowPerTopicInEnumOrderWithTheQosOfQosCpp) {
  std::set<std::string> names;
  for (int t = 0; t < kTopicCount; ++t) {
    const Topic topic = static_cast<Topic>(t);
    const TopicSpec& row = topic_table()[static_cast<std::size_t>(t)];
    SCOPED_TRACE(row.base_name);
    EXPECT_EQ(row.topic, topic);
    EXPECT_EQ(&topic_spec(topic), &row);
    EXPECT_TRUE(names.insert(row.base_name).second) << "two topics of one name";
    EXPECT_EQ(topic_name(topic), row.base_name);
    EXPECT_TRUE(row.qos == topic_qos(topic));
    // The row's message type is the one alternative a write may carry.
    for (std::size_t i = 0; i < std::variant_size_v<AnyMessage>; ++i) {
      const AnyMessage probe = [&]<std::size_t... I>(std::index_sequence<I...>) {
        AnyMessage m;
        ((i == I ? (m.emplace<I>(), 0) : 0), ...);
        return m;
      }(std::make_index_sequence<std::variant_size_v<AnyMessage>>{});
      EXPECT_EQ(message_matches_topic(topic, probe), i == row.message_index) << "alternative " << i;
    }
  }
  EXPECT_EQ(topic_spec(Topic::kControl).message_index, message_index<StepCommand>());
  EXPECT_EQ(topic_spec(Topic::kFrameDelivered).message_index, message_index<StepFrame>());
  EXPECT_EQ(topic_spec(Topic::kReady).qos.durability, Durability::kTransientLocal);
  EXPECT_EQ(topic_name(TopicKey(Topic::kFrameDelivered, 3)), "resbed_frame_delivered_to_3");
  EXPECT_THROW(topic_spec(static_cast<Topic>(kTopicCount)), TransportError);
}

}  // namespace
}  // namespace resbed
