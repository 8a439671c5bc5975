#include "operators/dialogue/dialogue.h"

#include <fmt/format.h>

#include "graph/options.h"
#include "graph/registry.h"

namespace deixis::ops {

namespace {
using Options = DialogueOp::Options;
const graph::OptionsSpec<Options>& Spec() {
  static const auto* s =
      &(new graph::OptionsSpec<Options>())
           ->Double("biggest_ratio", &Options::biggest_ratio, 1.0, 10.0, "",
                    "ask about the biggest when the silhouettes (view_area) differ by this ratio")
           .Double("answer_timeout_s", &Options::answer_timeout_s, 0.5, 120.0, "s",
                   "repeat the question after this, once, then give up")
           .Double("search_timeout_s", &Options::search_timeout_s, 0.5, 120.0, "s",
                   "no candidates this long after a point: say nothing is seen")
           .Double("approach_m", &Options::approach_m, 0.0, 3.0, "m",
                   "the base stops this far short of the pointed location")
           .Bool("acknowledge_unasked", &Options::acknowledge_unasked,
                 "acknowledge a yes/no when nothing was asked")
           .Double("engaged_s", &Options::engaged_s, 0.0, 3600.0, "s",
                   "a point later than this after a wave or an exchange is confirmed first "
                   "('shall I look over there?'); 0: every point is acted on at once")
           .Double("answer_lead_s", &Options::answer_lead_s, 0.0, 60.0, "s",
                   "a nod or shake that began more than this before the question was put is no "
                   "answer to it (ignored, with a health event)");
  return *s;
}
}  // namespace

graph::Contract DialogueOp::GetContract() {
  return graph::ContractBuilder(
             "dialogue",
             "paper 2.1.5 and 2.2: answers gestures, asks yes/no questions, picks the object")
      .In(kGestures)
      .In(kTargets)
      .In(kObjects)
      .In(kStatus)
      .In(kAnswers)
      .Out(kCommands)
      .Out(kQuestions)
      .Out(kDecisions)
      .Options(Spec())
      .Build();
}

namespace {
dialogue::Params ToParams(const DialogueOp::Options& o) {
  dialogue::Params d;
  d.biggest_ratio = static_cast<float>(o.biggest_ratio);
  d.answer_timeout_ns = static_cast<int64_t>(o.answer_timeout_s * 1e9);
  d.approach_m = static_cast<float>(o.approach_m);
  d.search_timeout_ns = static_cast<int64_t>(o.search_timeout_s * 1e9);
  d.acknowledge_unasked = o.acknowledge_unasked;
  d.engaged_ns = static_cast<int64_t>(o.engaged_s * 1e9);
  d.answer_lead_ns = static_cast<int64_t>(o.answer_lead_s * 1e9);
  return d;
}
msg::Vec3 V(const Eigen::Vector3f& v) { return msg::Vec3(v.x(), v.y(), v.z()); }
}  // namespace

DialogueOp::DialogueOp(const graph::Params& p) : d_(ToParams(Spec().From(p))) {}

void DialogueOp::Emit(graph::Context& ctx, const dialogue::Output& o, int64_t stamp) {
  for (const auto& c : o.commands) {
    auto& fbb = ctx.builder(kCommands);
    auto text = c.text.empty() ? 0 : fbb.CreateString(c.text);
    auto hdr = ctx.MakeHeader(kCommands, stamp);
    const msg::Vec3 goal = V(c.goal);
    const uint32_t id = next_id_++;
    if (c.kind == robot::Command::Kind::kShowObject) show_id_ = id;
    if (c.kind == robot::Command::Kind::kSay && o.question) question_say_id_ = id;
    ctx.Emit(kCommands,
             msg::CreateRobotCommand(fbb, hdr, id, robot::ToMessage(c.kind), &goal, text));
  }
  if (o.question) {
    auto& fbb = ctx.builder(kQuestions);
    auto text = fbb.CreateString(o.question->text);
    auto hdr = ctx.MakeHeader(kQuestions, stamp);
    const msg::Vec3 about = V(o.question->about);
    ctx.Emit(kQuestions,
             msg::CreateQuestion(fbb, hdr, ++question_id_,
                                 static_cast<msg::QuestionKind>(o.question->kind),
                                 static_cast<uint32_t>(o.question->candidate),
                                 static_cast<uint8_t>(o.question->attempt), text, &about));
  }
  if (o.decision) {
    auto& fbb = ctx.builder(kDecisions);
    auto hdr = ctx.MakeHeader(kDecisions, stamp);
    const msg::Vec3 obj = V(o.decision->object);
    ctx.Emit(kDecisions,
             msg::CreateDecision(fbb, hdr, static_cast<msg::DecisionOutcome>(o.decision->outcome),
                                 o.decision->candidate, &obj));
  }
  if (d_.deadline_ns() >= 0 && d_.deadline_ns() != scheduled_) {
    scheduled_ = d_.deadline_ns();
    ctx.ScheduleAt(scheduled_);
  }
}

Status DialogueOp::Process(graph::Context& ctx) {
  const int64_t now = ctx.NowNs();
  // A restart of the sensor side, seen on any of its streams, before the message is acted on.
  const int stream = ctx.Get(kGestures) ? 0 : ctx.Get(kTargets) ? 1 : ctx.Get(kObjects) ? 2 : -1;
  if (stream >= 0 && ctx.input() != nullptr && ctx.input()->header() != nullptr) {
    const uint64_t seq = ctx.input()->header()->seq();
    // Within one run a topic's sequence numbers only grow (by one, or more after drops): one that
    // does not is a new run's.
    if (seen_[stream] && seq <= last_seq_[stream]) {
      static constexpr const char* kNames[] = {"gestures", "targets", "objects"};
      const dialogue::State was = d_.state();
      dialogue::Output o = d_.OnSensorRestart();
      ctx.Report(msg::Severity::Warning,
                 fmt::format("{} began again (message {} after {}): the sensor side restarted; {}",
                             kNames[stream], seq, last_seq_[stream],
                             o.decision ? fmt::format("the {} under way is given up",
                                                      was == dialogue::State::kAsking ? "question"
                                                                                      : "search")
                                        : std::string("nothing was under way")));
      // Every stream of the sensor side starts again with it.
      for (bool& s : seen_) s = false;
      Emit(ctx, o, now);
    }
    seen_[stream] = true;
    last_seq_[stream] = seq;
  }
  if (const msg::GestureEvent* g = ctx.Get(kGestures)) {
    switch (g->gesture()) {
      case msg::GestureKind::Wave:
        Emit(ctx, d_.OnWave(now), now);
        break;
      case msg::GestureKind::Nod:
      case msg::GestureKind::Negate: {
        const bool yes = g->gesture() == msg::GestureKind::Nod;
        // Its begin (the stamp of its first frame) against when the question was put.
        const dialogue::Output o = d_.OnAnswer(yes, now, g->begin_ns() > 0 ? g->begin_ns() : -1);
        Emit(ctx, o, now);
        if (o.ignored)
          ctx.Report(msg::Severity::Info,
                     fmt::format("a {} that began {:.2f} s ago, before the question was put, is no "
                                 "answer to it: ignored",
                                 yes ? "nod" : "head shake",
                                 static_cast<double>(now - g->begin_ns()) * 1e-9));
        break;
      }
      case msg::GestureKind::PointAt:
        break;  // acted on with its target
    }
  } else if (const msg::PointingTarget* t = ctx.Get(kTargets)) {
    std::optional<Eigen::Vector3f> target;
    if (t->status() == msg::PointingStatus::Ok && t->target() != nullptr)
      target = Eigen::Vector3f(t->target()->x(), t->target()->y(), t->target()->z());
    Emit(ctx, d_.OnPoint(target, Eigen::Vector3f::Zero(), now), now);
  } else if (const msg::ObjectCandidates* o = ctx.Get(kObjects)) {
    std::vector<dialogue::Candidate> c;
    if (o->candidates() != nullptr)
      for (const auto* k : *o->candidates())
        if (k->centroid() != nullptr)
          // The silhouette; the floor hull in captures made before it existed (view_area 0).
          c.push_back({{k->centroid()->x(), k->centroid()->y(), k->centroid()->z()},
                       k->view_area() > 0 ? k->view_area() : k->hull_area()});
    std::optional<Eigen::Vector3f> searched;
    if (o->target() != nullptr)
      searched = Eigen::Vector3f(o->target()->x(), o->target()->y(), o->target()->z());
    Emit(ctx, d_.OnCandidates(c, now, searched), now);
  } else if (const msg::Answer* a = ctx.Get(kAnswers)) {
    if (a->value() != msg::AnswerValue::Unknown)
      Emit(ctx, d_.OnAnswer(a->value() == msg::AnswerValue::Yes, now), now);
  } else if (const msg::RobotStatus* s = ctx.Get(kStatus)) {
    const bool finished = s->state() == msg::RobotState::Completed ||
                          s->state() == msg::RobotState::Refused ||
                          s->state() == msg::RobotState::Failed;
    if (finished && s->command_id() == question_say_id_) {
      d_.OnQuestionSpoken(now);
      Emit(ctx, {}, now);  // reschedules the answer timer
    }
    if (s->command_id() == show_id_ && s->state() == msg::RobotState::Completed)
      Emit(ctx, d_.OnDelivered(now), now);
    if (s->command_id() == show_id_ && s->state() == msg::RobotState::Refused)
      Emit(ctx, d_.OnDelivered(now), now);
  }
  return OkStatus();
}

Status DialogueOp::OnTimer(graph::Context& ctx) {
  Emit(ctx, d_.OnTime(ctx.NowNs()), ctx.NowNs());
  return OkStatus();
}

DEIXIS_REGISTER_OPERATOR(DialogueOp);

}  // namespace deixis::ops
