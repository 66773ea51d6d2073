<?xml version="1.0" encoding="UTF-8"?>
<fmiBuildDescription fmiVersion="3.0">
  <BuildConfiguration modelIdentifier="Scale3" platform="aarch64-darwin">
    <SourceFileSet language="C99"><SourceFile name="does_not_exist.c"/></SourceFileSet>
  </BuildConfiguration>
  <BuildConfiguration modelIdentifier="Scale3">
    <SourceFileSet language="C99">
      <SourceFile name="Scale3.c"/>
      <PreprocessorDefinition name="GAIN" value="2.5"/>
      <PreprocessorDefinition name="UNUSED_OPTION" optional="true" value="1"/>
      <IncludeDirectory name="include"/>
    </SourceFileSet>
    <SourceFileSet language="C99" compilerOptions="-O1">
      <SourceFile name="offset.c"/>
      <PreprocessorDefinition name="OFFSET_TEXT" value="&quot;0.5&quot;"/>
      <IncludeDirectory name="include"/>
    </SourceFileSet>
  </BuildConfiguration>
</fmiBuildDescription>
