/* SPDX-License-Identifier: MIT */
/* pks-config-doc: renders the configuration table (capi/config/pks_config_table.h) as the
 * Markdown list of docs/c-api.md, "Parameters".
 *
 *   pks-config-doc               prints the list (between its two marker lines) on stdout
 *   pks-config-doc --check FILE  exit 0 when FILE holds exactly that list between the markers,
 *                                1 (and what differs) otherwise
 *   pks-config-doc --write FILE  replaces FILE's list between the markers with the table's
 *
 * An offline tool: it allocates (the file) and prints. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pks_config_table.h"

static const pks_config_field_t kRows[] = PKS_CONFIG_FIELDS_INIT;
#define ROW_COUNT (sizeof(kRows) / sizeof(kRows[0]))

#define RULE_DOC(ok, doc) doc,
static const char* const kRules[] = {PKS_CONFIG_RULES(RULE_DOC)};
#undef RULE_DOC
#define RULE_COUNT (sizeof(kRules) / sizeof(kRules[0]))

static const char kBegin[] =
    "<!-- BEGIN pks-config-doc: generated from capi/config/pks_config_table.h by "
    "`make config-doc`; test capi_doc_config_table checks it. Do not edit by hand. -->\n";
static const char kEnd[] = "<!-- END pks-config-doc -->\n";

/* The output, in one growing buffer. */
typedef struct buf_t {
  char* p;
  size_t n, cap;
} buf_t;

static void put(buf_t* b, const char* s) {
  const size_t len = strlen(s);
  if (b->n + len + 1 > b->cap) {
    size_t cap = b->cap ? b->cap : 4096;
    while (b->n + len + 1 > cap) cap *= 2;
    b->p = (char*)realloc(b->p, cap);
    if (b->p == NULL) {
      fprintf(stderr, "pks-config-doc: out of memory\n");
      exit(2);
    }
    b->cap = cap;
  }
  memcpy(b->p + b->n, s, len + 1);
  b->n += len;
}

/* A Markdown table cell: | escaped. */
static void put_cell(buf_t* b, const char* s) {
  char one[2] = {0, 0};
  for (; *s; ++s) {
    if (*s == '|') {
      put(b, "\\|");
    } else {
      one[0] = *s;
      put(b, one);
    }
  }
}

/* A number as the header writes it: 0, 1, 0.5, 3600, and powers of ten outside 0.01 .. 1000 as
 * 1e-3, 1e4, -1e6. */
static void put_num(buf_t* b, double v) {
  char s[64];
  const char* e;
  snprintf(s, sizeof(s), "%.0e", v);
  e = strchr(s, 'e');
  if (e != NULL && strtod(s, NULL) == v && (s[0] == '1' || (s[0] == '-' && s[1] == '1'))) {
    const long x = strtol(e + 1, NULL, 10);
    if (x <= -3 || x >= 4) {
      snprintf(s, sizeof(s), "%se%ld", v < 0 ? "-1" : "1", x);
      put(b, s);
      return;
    }
  }
  snprintf(s, sizeof(s), "%g", v);
  put(b, s);
}

static const char* cap_name(int cap) {
  switch (cap) {
    case PKS_CAP_ROLLOUTS: return "max_rollouts";
    case PKS_CAP_TREE_DEPTH: return "max_tree_depth";
    case PKS_CAP_BRANCH_Q: return "max_branch_q";
    case PKS_CAP_BRANCH_U: return "max_branch_u";
    default: return NULL;
  }
}

static void render(buf_t* b) {
  size_t i;
  put(b, kBegin);
  put(b,
      "\n| key | field of `pks_config_t` | valid | refused with | meaning |\n"
      "|---|---|---|---|---|\n");
  for (i = 0; i < ROW_COUNT; ++i) {
    const pks_config_field_t* r = &kRows[i];
    put(b, "| `");
    put(b, r->key);
    put(b, "` | `");
    put(b, r->field);
    put(b, "` | ");
    switch (r->kind) {
      case PKS_CFG_REAL:
        put(b, "[");
        put_num(b, r->min);
        put(b, ", ");
        put_num(b, r->max);
        put(b, "] | NOT_FINITE, CONFIG_INVALID");
        break;
      case PKS_CFG_INT:
        put_num(b, r->min);
        put(b, " .. ");
        put_num(b, r->max);
        if (cap_name(r->cap) != NULL) {
          put(b, ", at most the profile's `");
          put(b, cap_name(r->cap));
          put(b, "`");
        }
        put(b, " | CONFIG_INVALID");
        if (cap_name(r->cap) != NULL) put(b, ", CONFIG_EXCEEDS_PROFILE");
        break;
      case PKS_CFG_FLAG:
        put(b, "0 or 1 | BAD_ENUM");
        break;
      default:
        put_num(b, r->min);
        put(b, " .. ");
        put_num(b, r->max);
        put(b, " | BAD_ENUM");
        break;
    }
    put(b, " | ");
    put_cell(b, r->doc);
    put(b, " |\n");
  }
  put(b, "\nAnd, once every field is within its range (`PKS_ERR_CONFIG_INVALID` otherwise):\n\n");
  for (i = 0; i < RULE_COUNT; ++i) {
    put(b, "- ");
    put(b, kRules[i]);
    put(b, "\n");
  }
  put(b, "\n");
  put(b, kEnd);
}

static char* read_all(const char* path, size_t* n) {
  FILE* f = fopen(path, "rb");
  char* p;
  long len;
  if (f == NULL) return NULL;
  if (fseek(f, 0, SEEK_END) != 0 || (len = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0) {
    fclose(f);
    return NULL;
  }
  p = (char*)malloc((size_t)len + 1);
  if (p == NULL || fread(p, 1, (size_t)len, f) != (size_t)len) {
    free(p);
    fclose(f);
    return NULL;
  }
  p[len] = '\0';
  fclose(f);
  *n = (size_t)len;
  return p;
}

/* FILE's list: [*begin, *end) spans the begin marker to the end marker's newline. */
static int find_list(const char* text, const char** begin, const char** end) {
  const char* b = strstr(text, "<!-- BEGIN pks-config-doc");
  const char* e = b != NULL ? strstr(b, kEnd) : NULL;
  if (b == NULL || e == NULL) return 0;
  *begin = b;
  *end = e + strlen(kEnd);
  return 1;
}

/* The work of main; *text_out is the file read (main frees it and the rendered list on every
   path, so the sanitized build's leak check passes). */
static int run(int argc, char** argv, const buf_t* w, char** text_out) {
  const buf_t want = *w;
  const char *text, *b, *e;
  size_t n;
  if (argc == 1) {
    fputs(want.p, stdout);
    return 0;
  }
  if (argc != 3 || (strcmp(argv[1], "--check") != 0 && strcmp(argv[1], "--write") != 0)) {
    fprintf(stderr, "usage: pks-config-doc [--check FILE | --write FILE]\n");
    return 2;
  }
  text = *text_out = read_all(argv[2], &n);
  if (text == NULL) {
    fprintf(stderr, "pks-config-doc: cannot read %s\n", argv[2]);
    return 2;
  }
  if (!find_list(text, &b, &e)) {
    fprintf(stderr, "pks-config-doc: %s has no '<!-- BEGIN pks-config-doc' ... '%.*s' lines\n",
            argv[2], (int)(strlen(kEnd) - 1), kEnd);
    return 1;
  }
  if (strcmp(argv[1], "--check") == 0) {
    const size_t have_n = (size_t)(e - b);
    size_t i = 0, line = 1;
    if (have_n == want.n && memcmp(b, want.p, want.n) == 0) {
      printf("ok: %s's parameter list is the configuration table's\n", argv[2]);
      return 0;
    }
    while (i < have_n && i < want.n && b[i] == want.p[i]) {
      if (b[i] == '\n') ++line;
      ++i;
    }
    fprintf(stderr,
            "%s: the parameter list differs from capi/config/pks_config_table.h at its line %lu; "
            "run `make config-doc` (pks-config-doc --write %s). The table's version:\n%s",
            argv[2], (unsigned long)line, argv[2], want.p);
    return 1;
  } else {
    FILE* f = fopen(argv[2], "wb");
    if (f == NULL || fwrite(text, 1, (size_t)(b - text), f) != (size_t)(b - text) ||
        fwrite(want.p, 1, want.n, f) != want.n ||
        fwrite(e, 1, n - (size_t)(e - text), f) != n - (size_t)(e - text) || fclose(f) != 0) {
      fprintf(stderr, "pks-config-doc: cannot write %s\n", argv[2]);
      return 2;
    }
    printf("wrote %s's parameter list\n", argv[2]);
    return 0;
  }
}

int main(int argc, char** argv) {
  buf_t want = {NULL, 0, 0};
  char* text = NULL;
  int rc;
  render(&want);
  rc = run(argc, argv, &want, &text);
  free(text);
  free(want.p);
  return rc;
}
