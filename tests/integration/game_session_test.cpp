// The sample game, headless: scripted conversations drive NPC emotions, and ExtremeFace turns them
// into faces, sweat, tears and blush — deterministically.
#include <gtest/gtest.h>

#include <components/character.hpp>
#include <components/emotion.hpp>

#include "game.hpp"
#include "scene.hpp"

namespace {

std::unique_ptr<game::GameSession> make(const std::string& script, std::uint32_t npcs = 4, std::uint64_t seed = 1) {
  game::GameOptions o;
  o.script = script;
  o.npc_count = npcs;
  o.seed = seed;
  std::string error;
  auto s = game::create_session(o, error);
  EXPECT_NE(s, nullptr) << error;
  return s;
}

float felt(const game::GameSession& s, std::uint32_t seat, xf::EmotionKind k) {
  return s.world.get<xf::Emotion>(s.npcs.at(seat))[k];
}

}  // namespace

TEST(GameAppraisal, EachProvocationRaisesItsEmotionScaledByTemperament) {
  const game::Temperament jumpy{1.0f, 0.0f, 0.0f, 0.0f}, calm{0.0f, 0.0f, 0.0f, 0.0f};
  const auto scared = game::appraise(game::PlayerAction::scare, 1.0f, jumpy);
  const auto barely = game::appraise(game::PlayerAction::scare, 1.0f, calm);
  const auto fear = static_cast<std::size_t>(xf::EmotionKind::fear);
  EXPECT_GT(scared[fear], barely[fear]);
  EXPECT_GT(barely[fear], 0.0f);
  const auto news = game::appraise(game::PlayerAction::bad_news, 1.0f, {0, 0, 1, 0});
  EXPECT_GT(news[static_cast<std::size_t>(xf::EmotionKind::sadness)], 0.5f);
  EXPECT_LT(news[static_cast<std::size_t>(xf::EmotionKind::happiness)], 0.0f);
}

TEST(GameScript, BadLinesAreRefusedWithTheLineNumber) {
  std::vector<game::ScriptedAction> out;
  game::ScriptError err;
  EXPECT_FALSE(game::parse_script("0.5 0 talk\n1.0 0 dance\n", out, err));
  EXPECT_EQ(err.line, 2u);
  EXPECT_NE(err.message.find("dance"), std::string::npos);
  out.clear();
  EXPECT_FALSE(game::parse_script("nan 0 talk\n", out, err));
  EXPECT_FALSE(game::parse_script("1 0 scare 9\n", out, err));
  EXPECT_FALSE(game::parse_script("1 0 scare 1 extra\n", out, err));
  out.clear();
  EXPECT_TRUE(game::parse_script("# comment only\n\n2 1 amuse 1.5  # trailing comment\n", out, err));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].seat, 1u);
  EXPECT_FLOAT_EQ(out[0].strength, 1.5f);
}

TEST(GameSession, ScriptNamingAMissingSeatIsAClearError) {
  game::GameOptions o;
  o.npc_count = 2;
  o.script = "1 3 scare\n";
  std::string error;
  EXPECT_EQ(game::create_session(o, error), nullptr);
  EXPECT_NE(error.find("seat 3"), std::string::npos) << error;
}

TEST(GameSession, ScaredNpcFeelsFearThatFadesAfterwards) {
  auto s = make("0.1 0 scare 1.5\n", 1);
  game::advance(*s, 0.5);
  const float peak = felt(*s, 0, xf::EmotionKind::fear);
  EXPECT_GT(peak, 0.9f);
  game::advance(*s, 10.0);
  EXPECT_LT(felt(*s, 0, xf::EmotionKind::fear), 0.5f * peak);
}

// One evening played once for the tests that watch it (a 12 s session of four NPCs is the
// expensive part of this suite).
class Evening : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    session_ = make(std::string(game::default_script())).release();
    game::advance(*session_, 0.25);
    at_rest_ = game::body_signs(session_->world, session_->npcs[2]);
    game::advance(*session_, 11.75);
  }
  static void TearDownTestSuite() {
    delete session_;
    session_ = nullptr;
  }
  static game::GameSession* session_;
  static game::BodySigns at_rest_;
};
game::GameSession* Evening::session_ = nullptr;
game::BodySigns Evening::at_rest_{};

TEST_F(Evening, EachNpcFeelsTheirEmotion) {
  const auto& s = *session_;
  EXPECT_GT(felt(s, 0, xf::EmotionKind::fear), 0.5f) << "Ada is scared";
  EXPECT_GT(felt(s, 1, xf::EmotionKind::happiness), 0.6f) << "Bram laughs";
  EXPECT_GT(felt(s, 2, xf::EmotionKind::anger), 0.5f) << "Cleo is furious";
  EXPECT_GT(felt(s, 3, xf::EmotionKind::sadness), 0.7f) << "Dario weeps";
}

TEST(GameSession, SameSeedAndScriptGiveTheSameStateHash) {
  const std::string script = "0.2 0 scare 1.5\n0.5 1 bad_news 1.5\n1.0 0 scare 1.5\n";
  auto a = make(script, 2);
  auto b = make(script, 2);
  for (int second = 0; second < 4; ++second) {
    game::advance(*a, 1.0);
    game::advance(*b, 1.0);
    ASSERT_EQ(a->world.hash_state(), b->world.hash_state()) << "diverged in second " << second;
  }
}

TEST(GameSession, SnapshotMidConversationReplaysIdentically) {
  const std::string script = "0.2 0 scare 1.5\n0.5 1 bad_news 1.5\n1.0 0 scare 1.5\n3.0 1 amuse\n";
  auto full = make(script, 2);
  game::advance(*full, 4.0);
  auto first = make(script, 2);
  game::advance(*first, 2.5);
  const auto bytes = first->world.snapshot();
  auto resumed = make(script, 2);
  resumed->world.restore(bytes);
  game::advance(*resumed, 1.5);
  EXPECT_EQ(resumed->world.hash_state(), full->world.hash_state());
}

// Kept scared, Ada's beads grow, merge and run: drops on the skin and the wet trails they leave.
TEST(EveningLong, ScaredForHalfAMinuteTheSweatRuns) {
  std::string script;
  for (int t = 1; t < 30; t += 2) script += std::to_string(t) + " 0 scare 1.5\n";
  auto s = make(script, 1);
  game::advance(*s, 30.0);
  const auto ada = game::body_signs(s->world, s->npcs[0]);
  EXPECT_GT(ada.sweat_drops, 10u) << "beads grown past a drop's volume run as particles";
  EXPECT_GT(ada.wet_vertices, 50u) << "the sweat has run";
}

// The whole evening as a player watches it: Ada sweats and pales, Bram laughs until he cries,
// Cleo flushes with anger, Dario weeps.
TEST_F(Evening, EachNpcShowsTheBodySignsOfTheirEmotion) {
  const auto& w = session_->world;
  const auto at_rest = at_rest_;
  const auto ada = game::body_signs(w, session_->npcs[0]);
  const auto bram = game::body_signs(w, session_->npcs[1]);
  const auto cleo = game::body_signs(w, session_->npcs[2]);
  const auto dario = game::body_signs(w, session_->npcs[3]);

  EXPECT_GT(ada.sweat_beads, 100u) << "fear: beads over the forehead";
  EXPECT_EQ(ada.tear_drops, 0u);
  EXPECT_GT(bram.tear_drops, 0u) << "laughing until crying";
  EXPECT_EQ(bram.sweat_drops, 0u);
  EXPECT_EQ(bram.sweat_beads, 0u);
  EXPECT_GT(dario.tear_drops, 5u) << "sadness: tears running";
  EXPECT_EQ(dario.sweat_drops, 0u);

  auto redness = [](glm::vec3 c) { return c.r / std::max(c.g, 1.0f); };
  ASSERT_GT(at_rest.cheek_srgb.g, 0.0f) << "skin colour is computed from the first ticks";
  EXPECT_GT(redness(cleo.forehead_srgb), redness(at_rest.forehead_srgb)) << "anger flushes the forehead";
  EXPECT_GT(redness(cleo.forehead_srgb), redness(ada.forehead_srgb) + 0.05f) << "anger flushes, fear pales";
  EXPECT_GT(redness(bram.cheek_srgb), redness(ada.cheek_srgb)) << "happiness colours the cheeks";
  EXPECT_GT(ada.forehead_srgb.g, cleo.forehead_srgb.g) << "pallor is lighter than a flush";
}

// A crowd: 64 NPCs, the regulars at their table and 56 guests at tables of 8 further back, far
// (xf::Detail) unless in focus: their skin updates and the game's contagion and breathing every 4th
// tick, their sweat stays in the bead field; deterministic.
TEST(GameSession, SixtyFourNpcsRunDeterministicallyWithFarGuestsAtLowDetail) {
  const std::string script = "0.1 0 scare 1.5\n0.2 10 scare 1.5\n";  // a regular and a guest
  auto a = make(script, 64);
  auto b = make(script, 64);
  ASSERT_EQ(a->npcs.size(), 64u);
  game::advance(*a, 1.0);
  game::advance(*b, 1.0);
  EXPECT_EQ(a->world.hash_state(), b->world.hash_state());
  // The camera follows the player's last target: the scared guest is near, the other guests far.
  EXPECT_EQ(a->world.get<xf::Detail>(a->npcs[0]).level, xf::DetailLevel::near);
  EXPECT_EQ(a->world.get<xf::Detail>(a->npcs[10]).level, xf::DetailLevel::near) << "the guest in focus";
  EXPECT_EQ(a->world.get<xf::Detail>(a->npcs[11]).level, xf::DetailLevel::far);
  EXPECT_FALSE(a->world.get<xf::Character>(a->npcs[11]).sweat.is_null()) << "far NPCs keep their emitters";
  EXPECT_GT(felt(*a, 10, xf::EmotionKind::fear), 0.4f) << "the far guest still feels";
  // The guest's table-mates catch the fear (at the far guests' lower rate); the regulars do not.
  EXPECT_GT(felt(*a, 11, xf::EmotionKind::fear) + felt(*a, 9, xf::EmotionKind::fear), 0.0f);
  EXPECT_EQ(game::places_apart(0, 10, 64), game::far_apart);
}

// Mouse picking: a click on a face's centre in the table view picks that NPC; a click on the wall
// above the heads picks none.
TEST(GameSession, AClickOnAFacePicksThatNpc) {
  auto s = make("", 6);
  const int w = 640, h = 360;
  const xf::render::Camera cam = game::table_camera(*s, static_cast<float>(w) / static_cast<float>(h));
  const glm::mat4 clip = cam.projection(static_cast<float>(w) / static_cast<float>(h)) * cam.view();
  for (std::uint32_t seat = 0; seat < 6; ++seat) {
    const glm::vec4 c = clip * glm::vec4(game::seat_pose(seat, 6, s->head_frame).head_centre, 1.0f);
    const glm::vec2 pixel((c.x / c.w * 0.5f + 0.5f) * w, (0.5f - c.y / c.w * 0.5f) * h);
    EXPECT_EQ(game::pick_npc(*s, cam, w, h, pixel + glm::vec2(2.0f, -2.0f)), static_cast<int>(seat));
  }
  EXPECT_EQ(game::pick_npc(*s, cam, w, h, glm::vec2(5.0f, 5.0f)), -1) << "the top-left corner is no face";
}
