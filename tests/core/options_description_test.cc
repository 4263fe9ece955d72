#include "sges/core/options_description.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace sges {
namespace {

enum class Colour { kRed, kBlue };

struct Inner {
  double rate = 0.5;
  Colour colour = Colour::kRed;
};

struct Outer {
  int count = 3;
  std::int64_t big = 10;
  std::uint64_t seed = 7;
  bool on = true;
  Inner inner;
};

const OptionsDescription<Inner>& InnerDescription() {
  static const auto d = OptionsDescription<Inner>("Inner")
                            .Add(&Inner::rate, "rate", "rate", "A rate", NumberRange::Open(0, 1))
                            .AddChoice(&Inner::colour, "colour", "colour", "A colour", "Colour",
                                       {{Colour::kRed, "red"}, {Colour::kBlue, "blue"}});
  return d;
}

const OptionsDescription<Outer>& OuterDescription() {
  static const auto d =
      OptionsDescription<Outer>("Outer")
          .Add(&Outer::count, "count", "count", "A count", NumberRange::AtLeast(1).Or(0, "none"))
          .Add(&Outer::big, "big", "big", "A big count")
          .Add(&Outer::seed, "seed", "seed", "A seed")
          .AddNegated(&Outer::on, "on", "off", "Turn it off")
          .Nest(&Outer::inner, "inner", InnerDescription());
  return d;
}

TEST(OptionsDescription, FieldsCarryTheirKeysDefaultsAndOwners) {
  const auto fields = OuterDescription().fields();
  ASSERT_EQ(fields.size(), 6u);
  EXPECT_EQ(fields[4].name, "inner.rate");
  EXPECT_EQ(fields[4].owner, "Inner");
  EXPECT_EQ(fields[4].member, "rate");
  EXPECT_EQ(fields[4].key, "rate");
  EXPECT_EQ(std::get<double>(fields[4].default_value), 0.5);
  EXPECT_EQ(std::get<bool>(fields[3].default_value), false);  // "off" is the opposite of on = true
  EXPECT_EQ(fields[5].kind, OptionKind::kChoice);
  EXPECT_EQ(fields[5].choices, (std::vector<std::string>{"red", "blue"}));
}

TEST(OptionsDescription, SetAndGetConvertAndReachNestedMembers) {
  const auto& d = OuterDescription();
  Outer o;
  d.Set(&o, "rate", 0.25);
  EXPECT_EQ(o.inner.rate, 0.25);
  d.Set(&o, "count", 2.0);  // an integral double is an integer
  EXPECT_EQ(o.count, 2);
  d.Set(&o, "count", std::uint64_t{0});  // the special value outside the range
  EXPECT_EQ(o.count, 0);
  d.Set(&o, "colour", std::string("blue"));
  EXPECT_EQ(o.inner.colour, Colour::kBlue);
  d.Set(&o, "off", true);
  EXPECT_FALSE(o.on);
  EXPECT_EQ(std::get<bool>(d.Get(o, "off")), true);
  d.SetText(&o, "big", "1e7");  // a budget written as a double
  EXPECT_EQ(o.big, 10'000'000);
  d.SetText(&o, "seed", "18446744073709551615");
  EXPECT_EQ(o.seed, std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(std::get<std::string>(d.Get(o, "colour")), "blue");
}

// Each refusal is an OptionError naming the declaring type, the member, its key and the value; the struct
// keeps its value.
TEST(OptionsDescription, RefusalsAreStructuredAndLeaveTheStructAsItWas) {
  const auto& d = OuterDescription();
  Outer o;
  struct Case {
    const char* key;
    OptionValue value;
    const char* type;
    const char* member;
    const char* text;
    const char* reason;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const Case& c : std::vector<Case>{
           {"rate", 1.0, "Inner", "rate", "1", "must be in (0, 1)"},
           {"rate", nan, "Inner", "rate", "nan", "must be in (0, 1)"},
           {"rate", std::string("x"), "Inner", "rate", "x", "must be a number"},
           {"count", std::int64_t{-1}, "Outer", "count", "-1", "must be >= 1 (or 0 for none)"},
           {"count", 1.5, "Outer", "count", "1.5", "must be an integer from -2147483648 to 2147483647"},
           {"count", std::int64_t{1} << 40, "Outer", "count", "1099511627776",
            "must be an integer from -2147483648 to 2147483647"},
           {"seed", std::int64_t{-1}, "Outer", "seed", "-1",
            "must be an integer from 0 to 18446744073709551615"},
           {"off", std::int64_t{1}, "Outer", "on", "1", "must be true or false"},
           {"colour", std::string("green"), "Inner", "colour", "green", "is not a Colour (red or blue)"},
           {"nope", true, "Outer", "nope", "true", "is not an option of Outer"}}) {
    SCOPED_TRACE(c.key);
    try {
      d.Set(&o, c.key, c.value);
      ADD_FAILURE() << "accepted";
    } catch (const OptionError& e) {
      EXPECT_EQ(e.type(), c.type);
      EXPECT_EQ(e.field(), c.member);
      EXPECT_EQ(e.key(), c.key);
      EXPECT_EQ(e.value(), c.text);
      EXPECT_EQ(e.reason(), c.reason);
      EXPECT_EQ(std::string(e.what()),
                std::string(c.type) + ": " + c.member + " = " + c.text + " " + c.reason);
    }
  }
  EXPECT_EQ(d.ToJson(o), d.ToJson(Outer{}));
}

TEST(OptionsDescription, CheckNamesTheFirstRefusedFieldByItsPath) {
  Outer o;
  EXPECT_FALSE(OuterDescription().Check(o));
  o.inner.rate = 2.0;
  o.inner.colour = static_cast<Colour>(9);
  const Refusal r = OuterDescription().Check(o);
  EXPECT_EQ(r.field, "inner.rate");
  EXPECT_EQ(r.key, "rate");
  EXPECT_EQ(r.value, "2");
  o.inner.rate = 0.5;
  EXPECT_EQ(OuterDescription().Check(o).Text(), "inner.colour = 9 is not a Colour (red or blue)");
}

TEST(OptionsDescription, JsonRoundTripsAndRefusesUnknownKeys) {
  const auto& d = OuterDescription();
  Outer o;
  o.count = 0;
  o.big = -5;
  o.seed = 123;
  o.on = false;
  o.inner = {0.125, Colour::kBlue};
  const nlohmann::json j = d.ToJson(o);
  EXPECT_EQ(j.dump(), R"({"big":-5,"colour":"blue","count":0,"off":true,"rate":0.125,"seed":123})");
  Outer back;
  d.FromJson(j, &back);
  EXPECT_EQ(d.ToJson(back), j);
  EXPECT_THROW(d.FromJson({{"colour", "red"}, {"extra", 1}}, &back), OptionError);
  EXPECT_THROW(d.FromJson({{"rate", nullptr}}, &back), OptionError);
  EXPECT_THROW(d.FromJson(nlohmann::json::array(), &back), OptionError);
}

TEST(OptionsDescription, TwoFieldsWithOneKeyAreALogicError) {
  struct Two {
    int a = 0;
    int b = 0;
  };
  OptionsDescription<Two> d("Two");
  d.Add(&Two::a, "a", "x", "a");
  EXPECT_THROW(d.Add(&Two::b, "b", "x", "b"), std::logic_error);
}

// A renamed field keeps its old key: Set, SetText and FromJson take it, ToJson writes the new one.
TEST(OptionsDescription, AnAliasIsTheFieldsEarlierKey) {
  struct Renamed {
    int lambda = 4;
  };
  const auto d = OptionsDescription<Renamed>("Renamed")
                     .Add(&Renamed::lambda, "lambda", "lambda", "candidates", NumberRange::AtLeast(2))
                     .Alias("pop");
  Renamed o;
  d.SetText(&o, "pop", "6");
  EXPECT_EQ(o.lambda, 6);
  d.FromJson({{"pop", 8}}, &o);
  EXPECT_EQ(o.lambda, 8);
  EXPECT_EQ(d.ToJson(o).dump(), R"({"lambda":8})");
  ASSERT_NE(d.Find("pop"), nullptr);
  EXPECT_EQ(d.Find("pop")->key, "lambda");
  try {
    d.Set(&o, "pop", std::int64_t{1});
    ADD_FAILURE() << "accepted";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.key(), "lambda");  // refusals name the field's own key
  }
  OptionsDescription<Renamed> twice("Renamed");
  twice.Add(&Renamed::lambda, "lambda", "lambda", "candidates");
  EXPECT_THROW(twice.Alias("lambda"), std::logic_error);
}

TEST(NumberRange, TextSaysWhatIsAccepted) {
  EXPECT_EQ(NumberRange::Above(0).Text(false), "a finite number > 0");
  EXPECT_EQ(NumberRange::AtLeast(1).Text(true), ">= 1");
  EXPECT_EQ(NumberRange::RightOpen(0, 1).Text(false), "in [0, 1)");
  EXPECT_EQ(NumberRange::Open(0, 1).Text(false), "in (0, 1)");
  EXPECT_EQ(NumberRange::Closed(1, 8).Text(true), "in [1, 8]");
  EXPECT_EQ(NumberRange::AtLeast(2).Or(0, "auto").Text(true), ">= 2 (or 0 for auto)");
  EXPECT_EQ(NumberRange{}.Text(false), "a finite number");
  EXPECT_TRUE(NumberRange::RightOpen(0, 1).Accepts(0.0));
  EXPECT_FALSE(NumberRange::RightOpen(0, 1).Accepts(1.0));
  EXPECT_FALSE(NumberRange{}.Accepts(std::numeric_limits<double>::infinity()));
  EXPECT_TRUE(NumberRange::AtLeast(2).Or(0, "auto").Accepts(0.0));
  EXPECT_FALSE(NumberRange::AtLeast(2).Or(0, "auto").Accepts(1.0));
}

// A struct with a list of numbers, each checked by its range.
struct Weights {
  Eigen::VectorXd values;
};

const OptionsDescription<Weights>& WeightsDescription() {
  static const auto d = OptionsDescription<Weights>("Weights").AddNumbers(
      &Weights::values, "values", "weights", "Some weights", NumberRange::AtLeast(0));
  return d;
}

TEST(OptionsDescription, AListOfNumbersIsACommaListOnTheCommandLineAndAnArrayInJson) {
  const auto& d = WeightsDescription();
  const OptionField& f = *d.Find("weights");
  EXPECT_EQ(f.kind, OptionKind::kNumbers);
  EXPECT_EQ(std::get<std::vector<double>>(f.default_value), std::vector<double>{});
  EXPECT_EQ(f.Accepted(), "a comma list of numbers (or one number), each a finite number >= 0");
  Weights w;
  d.SetText(&w, "weights", "0.5,2, 3e1");
  EXPECT_EQ(w.values, Eigen::Vector3d(0.5, 2, 30));
  EXPECT_EQ(ToText(d.Get(w, "weights")), "0.5,2,30");
  EXPECT_EQ(d.ToJson(w), nlohmann::json::parse(R"({"weights": [0.5, 2.0, 30.0]})"));
  d.Set(&w, "weights", std::int64_t{4});  // one number is a list of one
  EXPECT_EQ(w.values, Eigen::VectorXd::Constant(1, 4.0));
  d.FromJson(nlohmann::json::parse(R"({"weights": [1, 2.5]})"), &w);
  EXPECT_EQ(w.values, Eigen::Vector2d(1, 2.5));
  d.SetText(&w, "weights", " ");
  EXPECT_EQ(w.values.size(), 0);
  d.Set(&w, "weights", std::vector<double>{7, 8});
  for (const std::string bad : {"1,-2", "x", "1,,2", ",1", "nan"}) {
    try {
      d.SetText(&w, "weights", bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const OptionError& e) {
      EXPECT_EQ(e.key(), "weights");
      EXPECT_EQ(e.value(), bad);
    }
  }
  EXPECT_EQ(w.values, Eigen::Vector2d(7, 8));  // a refused value leaves the field as it was
  try {
    d.Set(&w, "weights", std::vector<double>{1, -2, 3});
    ADD_FAILURE() << "accepted";
  } catch (const OptionError& e) {
    EXPECT_STREQ(e.what(), "Weights: values = 1,-2,3 has entry 1 = -2: each must be a finite number >= 0");
  }
  EXPECT_THROW(d.Set(&w, "weights", std::string("1")), OptionError);  // text goes through SetText
  EXPECT_THROW(d.FromJson(nlohmann::json::parse(R"({"weights": [1, true]})"), &w), OptionError);
}

}  // namespace
}  // namespace sges
