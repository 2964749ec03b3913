/* SPDX-License-Identifier: MIT */
/* pks_reward_parse (capi/src/reward_text.cpp) and the generated firmware initialiser
 * (tuning/predikcs_reward_tuned.h): black-box, C99, predikcs.h only. Every malformed case
 * returns its documented status and leaves the output untouched. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "capi_test_util.h"
#include "pks_cmocka.h"
#include "predikcs.h"
#include "predikcs_reward_tuned.h"

static const char kValid[] =
    "pks-reward 1\n"
    "# a comment line\n"
    "distance -50        # w1\n"
    "manipulability 5\n"
    "\n"
    "joint_limit\t-0.5\r\n"
    "limit_zone 0.1\n";

static pks_status_t parse(const char* s, pks_reward_t* r) { return pks_reward_parse(s, strlen(s), r); }

static void expect(const char* text, pks_status_t want) {
  pks_reward_t r;
  memset(&r, 0xA5, sizeof r);
  {
    pks_reward_t before = r;
    const pks_status_t st = parse(text, &r);
    if (st != want) fprintf(stderr, "text <<%s>>: got %d, want %d\n", text, (int)st, (int)want);
    assert_int_equal(st, want);
    assert_memory_equal(&r, &before, sizeof r); /* untouched on error */
  }
}

static void test_valid(void** s) {
  pks_reward_t r;
  (void)s;
  assert_int_equal(parse(kValid, &r), PKS_OK);
  assert_true(r.distance == -50.0);
  assert_true(r.manipulability == 5.0);
  assert_true(r.joint_limit == -0.5);
  assert_true(r.limit_zone_rad == 0.1);
  assert_true(r.acceleration == 0.0);
  /* Optional acceleration; any key order; no final newline; a comment right after a value. */
  assert_int_equal(parse("# header comment\npks-reward 1\nlimit_zone 0\nacceleration -1.5e-3\n"
                         "joint_limit +2\nmanipulability 1e6\ndistance -1E6#end", &r),
                   PKS_OK);
  assert_true(r.acceleration == -1.5e-3);
  assert_true(r.manipulability == 1e6 && r.distance == -1e6 && r.joint_limit == 2.0);
  assert_true(r.limit_zone_rad == 0.0);
  /* Edges of the ranges. */
  assert_int_equal(parse("pks-reward 1\ndistance -1000000\nmanipulability 0.0\njoint_limit .5\n"
                         "limit_zone 10\n", &r), PKS_OK);
  assert_true(r.joint_limit == 0.5 && r.limit_zone_rad == 10.0);
  /* len bounds the text: what follows is not read. */
  {
    char buf[256];
    snprintf(buf, sizeof buf, "%sGARBAGE", kValid);
    assert_int_equal(pks_reward_parse(buf, strlen(kValid), &r), PKS_OK);
  }
}

/* The conversion equals strtod's (correctly rounded) on the numbers the tool writes and more. */
static void test_numbers_exact(void** s) {
  static const char* nums[] = {"0.1",     "-0.5",    "12.34",   "-50",   "0.0001234", "1.5e-3",
                               "123456.789012345", "9.87654321e-10", "3.14159265358979",
                               "-0.000", "2.5E+2", "007.25", "1e-22", "9.99999e5", "0.3"};
  size_t i;
  (void)s;
  for (i = 0; i < sizeof nums / sizeof nums[0]; ++i) {
    char buf[128];
    pks_reward_t r;
    snprintf(buf, sizeof buf, "pks-reward 1\ndistance %s\nmanipulability 0\njoint_limit 0\nlimit_zone 0\n",
             nums[i]);
    assert_int_equal(parse(buf, &r), PKS_OK);
    if (r.distance != strtod(nums[i], NULL)) fprintf(stderr, "%s: %.17g\n", nums[i], r.distance);
    assert_true(r.distance == strtod(nums[i], NULL));
  }
}

static void test_malformed(void** s) {
  (void)s;
  /* Header */
  expect("", PKS_ERR_TEXT_FORMAT);
  expect("# only a comment\n", PKS_ERR_TEXT_FORMAT);
  expect("distance -50\nmanipulability 5\njoint_limit -0.5\nlimit_zone 0.1\n", PKS_ERR_TEXT_FORMAT);
  expect("pks-reward 2\ndistance -50\nmanipulability 5\njoint_limit -0.5\nlimit_zone 0.1\n",
         PKS_ERR_TEXT_FORMAT);
  expect("pks-reward\ndistance -50\n", PKS_ERR_TEXT_FORMAT);
  expect("pks-reward 1 extra\n", PKS_ERR_TEXT_FORMAT);
  /* Lines */
  expect("pks-reward 1\ndistance\n", PKS_ERR_TEXT_FORMAT);
  expect("pks-reward 1\ndistance -50 -40\n", PKS_ERR_TEXT_FORMAT);
  expect("pks-reward 1\ndistance = -50\n", PKS_ERR_TEXT_FORMAT);
  /* Numbers */
  expect("pks-reward 1\ndistance -5O\n", PKS_ERR_TEXT_FORMAT);
  expect("pks-reward 1\ndistance .\n", PKS_ERR_TEXT_FORMAT);
  expect("pks-reward 1\ndistance -\n", PKS_ERR_TEXT_FORMAT);
  expect("pks-reward 1\ndistance 1e\n", PKS_ERR_TEXT_FORMAT);
  expect("pks-reward 1\ndistance 1e+\n", PKS_ERR_TEXT_FORMAT);
  expect("pks-reward 1\ndistance 0x10\n", PKS_ERR_TEXT_FORMAT);
  expect("pks-reward 1\ndistance 1,5\n", PKS_ERR_TEXT_FORMAT);
  expect("pks-reward 1\ndistance --1\n", PKS_ERR_TEXT_FORMAT);
  expect("pks-reward 1\ndistance 1.2.3\n", PKS_ERR_TEXT_FORMAT);
  expect("pks-reward 1\ndistance 12345678901234567890123456789012345678901234567890123456789012345\n",
         PKS_ERR_TEXT_FORMAT); /* a token longer than 64 characters */
  /* Control characters */
  expect("pks-reward 1\ndistance -50\001\n", PKS_ERR_TEXT_FORMAT);
  {
    static const char nul[] = "pks-reward 1\ndistance -5\0000\nmanipulability 5\njoint_limit -0.5\nlimit_zone 0.1\n";
    pks_reward_t r;
    assert_int_equal(pks_reward_parse(nul, sizeof nul - 1, &r), PKS_ERR_TEXT_FORMAT);
  }
  /* Keys */
  expect("pks-reward 1\nDistance -50\n", PKS_ERR_TEXT_KEY);
  expect("pks-reward 1\nalpha 1\n", PKS_ERR_TEXT_KEY);
  expect("pks-reward 1\ndistance -50\ndistance -50\n", PKS_ERR_TEXT_KEY);
  expect("pks-reward 1\npks-reward 1\n", PKS_ERR_TEXT_KEY);
  expect("pks-reward 1\ndistance -50\nmanipulability 5\njoint_limit -0.5\n", PKS_ERR_TEXT_MISSING);
  expect("pks-reward 1\nmanipulability 5\njoint_limit -0.5\nlimit_zone 0.1\n", PKS_ERR_TEXT_MISSING);
  expect("pks-reward 1\n", PKS_ERR_TEXT_MISSING);
  /* Values */
  expect("pks-reward 1\ndistance nan\n", PKS_ERR_NOT_FINITE);
  expect("pks-reward 1\ndistance -inf\n", PKS_ERR_NOT_FINITE);
  expect("pks-reward 1\ndistance Infinity\n", PKS_ERR_NOT_FINITE);
  expect("pks-reward 1\ndistance -1000000.1\n", PKS_ERR_OUT_OF_RANGE);
  expect("pks-reward 1\nmanipulability 2e6\n", PKS_ERR_OUT_OF_RANGE);
  expect("pks-reward 1\njoint_limit 1e400\n", PKS_ERR_OUT_OF_RANGE);
  expect("pks-reward 1\nacceleration 1e99999999999\n", PKS_ERR_OUT_OF_RANGE);
  expect("pks-reward 1\nlimit_zone -0.1\n", PKS_ERR_OUT_OF_RANGE);
  expect("pks-reward 1\nlimit_zone 10.5\n", PKS_ERR_OUT_OF_RANGE);
  /* The first error in text order wins. */
  expect("pks-reward 1\ndistance nan\nfoo 1\n", PKS_ERR_NOT_FINITE);
  expect("pks-reward 1\nfoo 1\ndistance nan\n", PKS_ERR_TEXT_KEY);
}

static void test_arguments(void** s) {
  pks_reward_t r;
  static char big[PKS_REWARD_TEXT_MAX + 2];
  (void)s;
  assert_int_equal(pks_reward_parse(NULL, 0, &r), PKS_ERR_NULL);
  assert_int_equal(pks_reward_parse(kValid, strlen(kValid), NULL), PKS_ERR_NULL);
  memset(big, ' ', sizeof big);
  memcpy(big, kValid, strlen(kValid));
  assert_int_equal(pks_reward_parse(big, PKS_REWARD_TEXT_MAX, &r), PKS_OK); /* blanks after */
  assert_int_equal(pks_reward_parse(big, PKS_REWARD_TEXT_MAX + 1, &r), PKS_ERR_SIZE);
  assert_int_equal(pks_reward_parse(kValid, 0, &r), PKS_ERR_TEXT_FORMAT);
}

static char* read_all(const char* path, size_t* n) {
  FILE* f = fopen(path, "rb");
  char* buf;
  long len;
  assert_non_null(f);
  assert_int_equal(fseek(f, 0, SEEK_END), 0);
  len = ftell(f);
  assert_true(len > 0);
  rewind(f);
  buf = (char*)malloc((size_t)len);
  assert_non_null(buf);
  assert_int_equal(fread(buf, 1, (size_t)len, f), (size_t)len);
  fclose(f);
  *n = (size_t)len;
  return buf;
}

/* The committed weights file and the generated initialiser hold the same numbers, bit for bit,
 * and a controller starts with them. */
static void test_tuned_file_and_header(void** s) {
  static const pks_reward_t tuned = PKS_REWARD_TUNED_INIT;
  pks_reward_t r;
  size_t n = 0;
  char* text = read_all(PKS_SOURCE_DIR "/tuning/fetch.weights", &n);
  pks_config_t cfg;
  pks_block_t blk = {NULL, NULL, 0};
  pks_controller_t* ctl = NULL;
  (void)s;
  assert_int_equal(pks_reward_parse(text, n, &r), PKS_OK);
  free(text);
  assert_memory_equal(&r, &tuned, sizeof r);
  assert_int_equal(pks_config_default(&cfg, PKS_PRESET_PREDIKCS_LONG, "fetch_gripper"), PKS_OK);
  cfg.predikcs.reward = tuned;
  assert_int_equal(pks_block_alloc(&blk, pks_controller_size(cfg.profile)), 0);
  assert_int_equal(pks_init(blk.mem, blk.size, &cfg, &ctl), PKS_OK);
  assert_non_null(ctl);
  pks_block_free(&blk);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_valid),     cmocka_unit_test(test_numbers_exact),
      cmocka_unit_test(test_malformed), cmocka_unit_test(test_arguments),
      cmocka_unit_test(test_tuned_file_and_header),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
