/* SPDX-License-Identifier: Apache-2.0 */
/* fmu_describe.c — writes the controller FMU's model description from the variable table
 * of fmu_model.c (a build-time host tool: the XML and the binary come from one table and
 * one token, so they cannot disagree).
 *
 *   cabsusp-fmu-describe 2|3 DIR [SOURCE...]
 *     DIR/modelDescription.xml              FMI 2.0 or 3.0, co-simulation
 *     DIR/resources/cabsusp_ecu_token.txt   the instantiation token (fmu_check_resources)
 *   With SOURCE files (names inside the FMU's sources/, the C files to compile): FMI 2
 *   lists them in <SourceFiles>; FMI 3 writes DIR/sources/buildDescription.xml.
 * Exit: 0 written; 2 bad usage or a file that cannot be written (PATH: why).
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fmu_model.h"

#define DESCRIBE_PATH_MAX 4096U

static const char *const describe_fmi2_types[] = {
    "Boolean", "Integer", "Integer", "Integer", "Integer", "Integer", "Integer", "Enumeration"
};
static const char *const describe_fmi3_types[] = {
    "Boolean", "UInt8", "UInt16", "UInt32", "Int8", "Int16", "Int32", "Enumeration"
};
static const char *const describe_causality[] = { "input", "parameter", "output" };

static const char describe_model_text[] =
    "cabsusp semiactive cab suspension controller (the unchanged firmware, one 1 kHz tick per "
    "0.001 s communication step): six ADC counts in, damper currents and diagnostics out";

/* Text with the five XML special characters escaped. */
static void describe_xml_text(FILE *f, const char *text)
{
    const char *p;
    for (p = text; *p != '\0'; p++) {
        switch (*p) {
        case '&':  fputs("&amp;", f); break;
        case '<':  fputs("&lt;", f); break;
        case '>':  fputs("&gt;", f); break;
        case '"':  fputs("&quot;", f); break;
        case '\'': fputs("&apos;", f); break;
        default:   fputc(*p, f); break;
        }
    }
}

static FILE *describe_open(const char *dir, const char *sub, const char *name)
{
    char path[DESCRIBE_PATH_MAX];
    FILE *f;
    (void)snprintf(path, sizeof path, "%s/%s%s", dir, sub, name);
    f = fopen(path, "w");
    if (f == NULL) {
        fprintf(stderr, "cabsusp-fmu-describe: %s: %s\n", path, strerror(errno));
    }
    return f;
}

static int describe_close(FILE *f, const char *name)
{
    int bad = ferror(f);
    if (fclose(f) != 0) {
        bad = 1;
    }
    if (bad != 0) {
        fprintf(stderr, "cabsusp-fmu-describe: %s: write failed\n", name);
    }
    return (bad != 0) ? 2 : 0;
}

static void describe_modes(FILE *f, int fmi)
{
    uint32_t i;
    fputs(fmi == 2 ? "  <TypeDefinitions>\n    <SimpleType name=\"Mode\">\n      <Enumeration>\n"
                   : "  <TypeDefinitions>\n    <EnumerationType name=\"Mode\">\n", f);
    for (i = 0U; i < CS_NUM_MODES; i++) {
        fprintf(f, "%s<Item name=\"%s\" value=\"%lu\"/>\n", fmi == 2 ? "        " : "      ",
                fmu_mode_names[i], (unsigned long)i);
    }
    fputs(fmi == 2 ? "      </Enumeration>\n    </SimpleType>\n  </TypeDefinitions>\n"
                   : "    </EnumerationType>\n  </TypeDefinitions>\n", f);
}

static void describe_common(FILE *f)
{
    fputs("  <LogCategories>\n"
          "    <Category name=\"logStatusError\" description=\"a refused call and why (always "
          "sent)\"/>\n"
          "    <Category name=\"logConfig\" description=\"the configuration handed to the "
          "firmware\"/>\n"
          "  </LogCategories>\n", f);
    fprintf(f, "  <DefaultExperiment startTime=\"0\" stepSize=\"%g\"/>\n", FMU_STEP_S);
}

/* The value attributes of v (start, min, max) for inputs and parameters. */
static void describe_values(FILE *f, const fmu_var_t *v)
{
    if (v->causality != FMU_CAUSALITY_OUTPUT) {
        fprintf(f, " start=\"%lld\"", (long long)fmu_var_start(v));
        if (v->type != FMU_T_BOOL) {
            fprintf(f, " min=\"%lld\" max=\"%lld\"", (long long)v->min, (long long)v->max);
        }
    }
}

static void describe_variable_head(FILE *f, const fmu_var_t *v, uint32_t vr)
{
    fprintf(f, "name=\"%s\" valueReference=\"%lu\" causality=\"%s\" variability=\"%s\"",
            v->name, (unsigned long)vr, describe_causality[v->causality],
            (v->causality == FMU_CAUSALITY_PARAMETER) ? "tunable" : "discrete");
    fputs(" description=\"", f);
    describe_xml_text(f, v->description);
    fputc('"', f);
}

static int describe_fmi2(const char *dir, int n_sources, char *const sources[])
{
    char token[FMU_TOKEN_LEN];
    uint32_t vr;
    int i;
    FILE *f = describe_open(dir, "", "modelDescription.xml");
    if (f == NULL) {
        return 2;
    }
    fmu_token(token);
    fprintf(f, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
               "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"%s\" guid=\"%s\"\n"
               "  description=\"%s\"\n"
               "  generationTool=\"cabsusp fmu_describe\" numberOfEventIndicators=\"0\">\n"
               "  <CoSimulation modelIdentifier=\"%s\" canHandleVariableCommunicationStepSize=\"false\"\n"
               "    canInterpolateInputs=\"false\" canGetAndSetFMUstate=\"false\" "
               "canSerializeFMUstate=\"false\">\n",
            FMU_MODEL_IDENTIFIER, token, describe_model_text, FMU_MODEL_IDENTIFIER);
    if (n_sources > 0) {
        fputs("    <SourceFiles>\n", f);
        for (i = 0; i < n_sources; i++) {
            fprintf(f, "      <File name=\"%s\"/>\n", sources[i]);
        }
        fputs("    </SourceFiles>\n", f);
    }
    fputs("  </CoSimulation>\n", f);
    describe_modes(f, 2);
    describe_common(f);
    fputs("  <ModelVariables>\n", f);
    for (vr = 0U; vr < fmu_var_count(); vr++) {
        const fmu_var_t *v = fmu_var(vr);
        fprintf(f, "    <!-- index %lu -->\n    <ScalarVariable ", (unsigned long)(vr + 1U));
        describe_variable_head(f, v, vr);
        if (v->causality == FMU_CAUSALITY_PARAMETER) {
            fputs(" initial=\"exact\"", f);
        }
        fprintf(f, ">\n      <%s", describe_fmi2_types[v->type]);
        if (v->type == FMU_T_MODE) {
            fputs(" declaredType=\"Mode\"", f);
        }
        describe_values(f, v);
        fputs("/>\n    </ScalarVariable>\n", f);
    }
    fputs("  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n", f);
    /* No direct feedthrough: an output changes only inside a step (fmu_model.h). */
    for (vr = 0U; vr < fmu_var_count(); vr++) {
        if (fmu_var(vr)->causality == FMU_CAUSALITY_OUTPUT) {
            fprintf(f, "      <Unknown index=\"%lu\" dependencies=\"\"/>\n",
                    (unsigned long)(vr + 1U));
        }
    }
    fputs("    </Outputs>\n    <InitialUnknowns>\n", f);
    for (vr = 0U; vr < fmu_var_count(); vr++) {
        if (fmu_var(vr)->causality == FMU_CAUSALITY_OUTPUT) {
            fprintf(f, "      <Unknown index=\"%lu\" dependencies=\"\"/>\n",
                    (unsigned long)(vr + 1U));
        }
    }
    fputs("    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n", f);
    return describe_close(f, "modelDescription.xml");
}

static int describe_fmi3(const char *dir, int n_sources, char *const sources[])
{
    char token[FMU_TOKEN_LEN];
    uint32_t vr;
    int i;
    int rc;
    FILE *f = describe_open(dir, "", "modelDescription.xml");
    if (f == NULL) {
        return 2;
    }
    fmu_token(token);
    fprintf(f, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
               "<fmiModelDescription fmiVersion=\"3.0\" modelName=\"%s\" instantiationToken=\"%s\"\n"
               "  description=\"%s\"\n"
               "  generationTool=\"cabsusp fmu_describe\">\n"
               "  <CoSimulation modelIdentifier=\"%s\" canHandleVariableCommunicationStepSize=\"false\"\n"
               "    fixedInternalStepSize=\"%g\" hasEventMode=\"false\" "
               "canGetAndSetFMUState=\"false\" canSerializeFMUState=\"false\"/>\n",
            FMU_MODEL_IDENTIFIER, token, describe_model_text, FMU_MODEL_IDENTIFIER,
            FMU_STEP_S);
    describe_modes(f, 3);
    describe_common(f);
    fputs("  <ModelVariables>\n", f);
    fprintf(f, "    <Float64 name=\"time\" valueReference=\"%lu\" causality=\"independent\" "
               "variability=\"continuous\" description=\"simulation time, s\"/>\n",
            (unsigned long)fmu_var_count());
    for (vr = 0U; vr < fmu_var_count(); vr++) {
        const fmu_var_t *v = fmu_var(vr);
        fprintf(f, "    <%s ", describe_fmi3_types[v->type]);
        describe_variable_head(f, v, vr);
        if (v->type == FMU_T_MODE) {
            fputs(" declaredType=\"Mode\"", f);
        }
        describe_values(f, v);
        fputs("/>\n", f);
    }
    fputs("  </ModelVariables>\n  <ModelStructure>\n", f);
    for (vr = 0U; vr < fmu_var_count(); vr++) {
        if (fmu_var(vr)->causality == FMU_CAUSALITY_OUTPUT) {
            fprintf(f, "    <Output valueReference=\"%lu\" dependencies=\"\"/>\n",
                    (unsigned long)vr);
        }
    }
    for (vr = 0U; vr < fmu_var_count(); vr++) {
        if (fmu_var(vr)->causality == FMU_CAUSALITY_OUTPUT) {
            fprintf(f, "    <InitialUnknown valueReference=\"%lu\" dependencies=\"\"/>\n",
                    (unsigned long)vr);
        }
    }
    fputs("  </ModelStructure>\n</fmiModelDescription>\n", f);
    rc = describe_close(f, "modelDescription.xml");
    if ((rc == 0) && (n_sources > 0)) {
        f = describe_open(dir, "sources/", "buildDescription.xml");
        if (f == NULL) {
            return 2;
        }
        fprintf(f, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                   "<fmiBuildDescription fmiVersion=\"3.0\">\n"
                   "  <BuildConfiguration modelIdentifier=\"%s\">\n"
                   "    <SourceFileSet language=\"C99\">\n", FMU_MODEL_IDENTIFIER);
        for (i = 0; i < n_sources; i++) {
            fprintf(f, "      <SourceFile name=\"%s\"/>\n", sources[i]);
        }
        fputs("    </SourceFileSet>\n  </BuildConfiguration>\n</fmiBuildDescription>\n", f);
        rc = describe_close(f, "sources/buildDescription.xml");
    }
    return rc;
}

int main(int argc, char **argv)
{
    int rc;
    FILE *f;
    char token[FMU_TOKEN_LEN];
    if ((argc < 3) || ((strcmp(argv[1], "2") != 0) && (strcmp(argv[1], "3") != 0))) {
        fputs("usage: cabsusp-fmu-describe 2|3 DIR [SOURCE...]\n", stderr);
        return 2;
    }
    rc = (argv[1][0] == '2') ? describe_fmi2(argv[2], argc - 3, &argv[3])
                             : describe_fmi3(argv[2], argc - 3, &argv[3]);
    if (rc == 0) {
        f = describe_open(argv[2], "resources/", FMU_RESOURCE_FILE);
        if (f == NULL) {
            return 2;
        }
        fmu_token(token);
        fprintf(f, "%s\n", token);
        rc = describe_close(f, FMU_RESOURCE_FILE);
    }
    return rc;
}
