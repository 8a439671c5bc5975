#include "operators/gestures/gesture_bank.h"

#include <algorithm>
#include <cmath>

namespace deixis::gestures {

namespace {
dtw::Distance WaveDistance(float alpha) {
  dtw::Distance d;
  d.kind = dtw::Distance::Kind::kWeightedL1;
  d.dims = 2;
  d.weights = {alpha, 1.0f - alpha, 0.0f};
  return d;
}
dtw::Distance HeadDistance() {
  dtw::Distance d;
  d.kind = dtw::Distance::Kind::kHamming;
  d.dims = 3;
  return d;
}
}  // namespace

DtwBank::DtwBank(const GestureParams& p, unsigned kinds)
    : swings_(p.face.method == "swings"),
      wave_swings_(p.wave.method != "dtw"),
      wave_dtw_(p.wave.method != "swings"),
      nod_swings_(p.nod.swings),
      nod_face_swings_(p.nod.swings),
      negate_swings_(p.negate.swings),
      nod_head_(p.nod.signal != "face"),
      nod_face_(p.nod.signal != "head"),
      left_swings_(p.wave.swings),
      right_swings_(p.wave.swings),
      kinds_(kinds),
      merge_gap_(p.merge_gap_frames),
      nod_swings_max_(p.nod.swings.max_swing_frames),
      // A pause of up to a swing's length between the swings of a waving does not end it
      // (UTKinect's subjects rest their arms at the sides or over the head between waves).
      wave_merge_gap_(p.wave.method != "dtw"
                          ? std::max<int64_t>(p.merge_gap_frames, p.wave.swings.max_swing_frames)
                          : p.merge_gap_frames) {
  ForgetLastEnds();
  const int64_t gap = p.max_gap_frames, face_gap = p.max_gap_frames + p.face.every_f;
  rec_.push_back({Kind::kWave, Side::kLeft,
                  dtw::StreamingDtw(p.wave.model, WaveDistance(p.wave.alpha), p.wave.mu), gap});
  rec_.push_back({Kind::kWave, Side::kRight,
                  dtw::StreamingDtw(p.wave.model, WaveDistance(p.wave.alpha), p.wave.mu), gap});
  rec_.push_back({Kind::kNod, Side::kNone, dtw::StreamingDtw(p.nod.model, HeadDistance(), p.nod.mu),
                  face_gap});
  rec_.push_back({Kind::kNegate, Side::kNone,
                  dtw::StreamingDtw(p.negate.model, HeadDistance(), p.negate.mu), face_gap});
}

void DtwBank::ForgetLastEnds() {
  for (auto& k : last_end_)
    for (auto& a : k) a = -1000000;
}

void DtwBank::Emit(Detection d, std::vector<Detection>* out) {
  // Waves of the two hands are one gesture; nod and negate have no arm.
  int64_t& last = last_end_[static_cast<int>(d.kind)][0];
  if (d.begin - last <= (d.kind == Kind::kWave ? wave_merge_gap_ : merge_gap_))
    d.continuation = true;
  last = std::max(last, d.end);
  out->push_back(d);
}

void DtwBank::Report(Recogniser& r, const dtw::Match& m, int64_t at, std::vector<Detection>* out) {
  const float mu = r.dtw.threshold();
  const float conf = mu > 0 ? std::clamp(1.0f - m.cost / mu, 0.0f, 1.0f) : 0.0f;
  Emit({r.kind, r.arm, m.begin, m.end, m.cost, at, false, conf}, out);
}

void DtwBank::Feed(Recogniser& r, int64_t index, const dtw::Feature& s,
                   std::vector<Detection>* out) {
  // A long loss of tracking: what came before cannot continue into what comes after.
  if (r.last >= 0 && index - r.last > r.max_gap) {
    if (auto m = r.dtw.Flush()) Report(r, *m, index, out);
    r.dtw.Reset();
  }
  r.last = index;
  // Announce the gesture as soon as eq. 5 holds (as the paper does), and report its best alignment
  // when it is final: that one continues the announced gesture.
  std::optional<dtw::Match> onset;
  std::optional<dtw::Match> m = r.dtw.Push(index, s, &onset);
  if (m) Report(r, *m, index, out);
  if (onset) Report(r, *onset, index, out);
}

void DtwBank::Push(const FrameInput& f, std::vector<Detection>* out) {
  if (f.index == last_index_) return;  // the same frame again: nothing new
  if (last_index_ >= 0 && f.index < last_index_) {
    Flush(out);
    for (auto& r : rec_) {
      r.dtw.Reset();
      r.last = -1;
    }
    ForgetLastEnds();
    last_face_ = -1;
  }
  last_index_ = f.index;
  const bool wave = kinds_ & (1u << static_cast<int>(Kind::kWave));
  if (wave && wave_swings_) {
    HandSwing(left_swings_, Side::kLeft, f, out);
    HandSwing(right_swings_, Side::kRight, f, out);
  }
  if (wave && wave_dtw_ && f.left.valid)
    Feed(rec_[0], f.index, {f.left.neck_hand, f.left.elbow_angle, 0}, out);
  if (wave && wave_dtw_ && f.right.valid)
    Feed(rec_[1], f.index, {f.right.neck_hand, f.right.elbow_angle, 0}, out);
  if (swings_) {
    if (kinds_ & (1u << static_cast<int>(Kind::kNod))) {
      // The head joint's pitch counts while the face has been seen within the last swing: a person
      // answering the robot faces it (the face tracker loses the face only at the bottom of a nod),
      // and a skeleton's head joint alone swings by as much with every step, bend or kick (MSR
      // Action3D: 139 false nods in 16 minutes of other activity without this).
      if (f.face.tracked) last_face_ = f.index;
      const bool facing = last_face_ >= 0 && f.index - last_face_ <= nod_swings_max_;
      if (nod_head_) {
        scratch_.clear();
        nod_swings_.Push(f.index, f.head_valid && facing, f.head_pitch, f.head_tilt, &scratch_);
        Swings(nod_swings_, Kind::kNod, scratch_, out);
      }
      // The face's own pitch swings 30-60 degrees in a nod where the head joint moves 6-30 (HuPBA);
      // the face is lost at the lowest point, and those frames are skipped: the turning point is
      // the last pitch seen before the loss (a loss longer than a swing ends the nod).
      if (nod_face_) {
        scratch_.clear();
        nod_face_swings_.Push(f.index, f.face.tracked, f.face.pitch, f.face.yaw, &scratch_);
        Swings(nod_face_swings_, Kind::kNod, scratch_, out);
      }
    }
    if (kinds_ & (1u << static_cast<int>(Kind::kNegate))) {
      scratch_.clear();
      negate_swings_.Push(f.index, f.face.tracked, f.face.yaw, f.face.pitch, &scratch_);
      Swings(negate_swings_, Kind::kNegate, scratch_, out);
    }
  } else if (f.face_valid) {
    const dtw::Feature s{float(f.pitch), float(f.roll), float(f.yaw)};
    if (kinds_ & (1u << static_cast<int>(Kind::kNod))) Feed(rec_[2], f.index, s, out);
    if (kinds_ & (1u << static_cast<int>(Kind::kNegate))) Feed(rec_[3], f.index, s, out);
  }
}

// A recognised oscillation is the gesture; its end, when the swings stop, is a continuation.
void DtwBank::Swings(HeadSwings&, Kind kind, const std::vector<HeadSwings::Event>& ev,
                     std::vector<Detection>* out) {
  for (const auto& e : ev)
    Emit({kind, Side::kNone, e.begin, e.end, 0.0f, e.end, e.type == HeadSwings::Event::Type::kEnded,
          e.confidence},
         out);
}

void DtwBank::WaveEvents(Side side, std::vector<Detection>* out) {
  for (const auto& e : wave_scratch_)
    Emit({Kind::kWave, side, e.begin, e.end, 0.0f, e.end, e.type == WaveSwings::Event::Type::kEnded,
          e.confidence},
         out);
}

void DtwBank::HandSwing(WaveSwings& w, Side side, const FrameInput& f,
                        std::vector<Detection>* out) {
  const ArmInput& a = side == Side::kLeft ? f.left : f.right;
  const ArmInput& other = side == Side::kLeft ? f.right : f.left;
  WaveSwings::Sample s;
  s.valid = a.valid;
  s.hand = a.hand;
  s.shoulder = a.shoulder;
  s.other_valid = other.valid;
  s.other_hand = other.hand;
  if (f.body_valid) {
    s.up = f.up;
    s.lateral = f.lateral;
  }
  wave_scratch_.clear();
  w.Push(f.index, s, &wave_scratch_);
  WaveEvents(side, out);
}

void DtwBank::Flush(std::vector<Detection>* out) {
  if (wave_swings_)
    for (auto [w, side] :
         {std::pair{&left_swings_, Side::kLeft}, std::pair{&right_swings_, Side::kRight}}) {
      wave_scratch_.clear();
      w->Flush(&wave_scratch_);
      WaveEvents(side, out);
    }
  for (auto& r : rec_)
    if (auto m = r.dtw.Flush()) Report(r, *m, r.last, out);
  if (swings_) {
    scratch_.clear();
    nod_swings_.Flush(&scratch_);
    Swings(nod_swings_, Kind::kNod, scratch_, out);
    scratch_.clear();
    nod_face_swings_.Flush(&scratch_);
    Swings(nod_face_swings_, Kind::kNod, scratch_, out);
    scratch_.clear();
    negate_swings_.Flush(&scratch_);
    Swings(negate_swings_, Kind::kNegate, scratch_, out);
  }
}

}  // namespace deixis::gestures
